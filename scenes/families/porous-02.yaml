# yaml-language-server: $schema=../../backend/heapseg/schemas/scene.schema.json
format: heapseg-scene/1
name: porous-02
description: A random heap of 10 objects, mostly flats, half of them porous; the hardest porous case.
random:
  count: 10
  mix: {parcel: 0.3, flat: 0.6, tube: 0.1}
  porous: 0.5
  spread: 0.3
  flexible: true
  seed: 0
