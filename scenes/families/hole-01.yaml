# yaml-language-server: $schema=../../backend/heapseg/schemas/scene.schema.json
format: heapseg-scene/1
name: hole-01
description: A random mail heap of 12 objects, about a third with a hole through them (suction on the hole
  leaks, range data shows a gap inside the region).
random:
  count: 12
  mix: {parcel: 0.4, flat: 0.4, tube: 0.2}
  hole: 0.3
  spread: 0.28
  flexible: true
  seed: 0
