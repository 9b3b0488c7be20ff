# yaml-language-server: $schema=../../backend/heapseg/schemas/scene.schema.json
format: heapseg-scene/1
name: mail-02
description: A random heap of 12 pieces of mail, mixed as in the paper, poured over a quarter of each side of
  the tray so that it piles several layers high in the middle.
random:
  count: 12
  mix: {parcel: 0.4, flat: 0.4, tube: 0.2}
  spread: 0.26
  flexible: true
  seed: 0
