# yaml-language-server: $schema=../../backend/heapseg/schemas/scene.schema.json
format: heapseg-scene/1
name: paper
description: The paper's heap, the default of the experiments. 15 pieces of mail "stacked at random to an
  average of five object layers" (layer by layer, a pyramid; the layers are the true support graph's longest
  chain), mixed as the mail stream is (flats most common, parcels, a few tubes), every object under one
  pound, every flat flexible. The episode's seed replaces the heap's seed, so each seed is another heap.
random:
  count: 15
  mix: {parcel: 0.3, flat: 0.6, tube: 0.1}
  flexible: true
  layers: 5
  spread: 0.85
  seed: 0
