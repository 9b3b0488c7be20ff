# yaml-language-server: $schema=../../backend/heapseg/schemas/scene.schema.json
format: heapseg-scene/1
name: mail-01
description: A random heap of 10 pieces of mail poured onto the middle of the tray, mixed as in the paper
  (parcels, flats, tubes 2:2:1), spread over a third of the tray so that it piles where it lands. The episode's
  seed replaces the heap's seed, so each seed is another heap.
random:
  count: 10
  mix: {parcel: 0.4, flat: 0.4, tube: 0.2}
  spread: 0.32
  flexible: true
  seed: 0
