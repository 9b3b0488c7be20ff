# yaml-language-server: $schema=../../backend/heapseg/schemas/scene.schema.json
format: heapseg-scene/1
name: mail-03
description: A random heap of 15 pieces of mail, mixed as in the paper, poured over a fifth of each side of the
  tray, the tallest pile of the family (about five layers where it piles).
random:
  count: 15
  mix: {parcel: 0.4, flat: 0.4, tube: 0.2}
  spread: 0.22
  flexible: true
  seed: 0
