# yaml-language-server: $schema=../backend/heapseg/schemas/scene.schema.json
format: heapseg-scene/1
name: paper-heap
description: A random heap of 15 pieces of mail (parcels, flats, tubes), poured in waves onto the middle of
  the tray as in the paper's experiments. Every object weighs under one pound.
random:
  count: 15
  mix: {parcel: 0.4, flat: 0.4, tube: 0.2}
  porous: 0.0
  seed: 7
