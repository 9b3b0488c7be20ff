# yaml-language-server: $schema=../../backend/heapseg/schemas/scene.schema.json
format: heapseg-scene/1
name: paper-unstable
description: Ten pieces of mail stacked to three layers with more tubes and rolls than the mail stream has
  (a quarter); an unstable heap (overlapped, with tubes).
random:
  count: 10
  mix: {parcel: 0.3, flat: 0.45, tube: 0.25}
  flexible: true
  layers: 3
  spread: 0.85
  seed: 0
