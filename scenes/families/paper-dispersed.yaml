# yaml-language-server: $schema=../../backend/heapseg/schemas/scene.schema.json
format: heapseg-scene/1
name: paper-dispersed
description: Five pieces of the mail stream laid out in one layer over most of the tray, side by side; a
  dispersed heap (no object on another) unless two came to rest touching.
random:
  count: 5
  mix: {parcel: 0.3, flat: 0.6, tube: 0.1}
  flexible: true
  layers: 1
  spread: 0.9
  seed: 0
