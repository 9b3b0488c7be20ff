# yaml-language-server: $schema=../../backend/heapseg/schemas/scene.schema.json
format: heapseg-scene/1
name: paper-overlapped
description: Ten parcels and flats stacked to three layers, no tubes; an overlapped heap (no cycle, nothing
  that rolls).
random:
  count: 10
  mix: {parcel: 0.35, flat: 0.65}
  flexible: true
  layers: 3
  spread: 0.85
  seed: 0
