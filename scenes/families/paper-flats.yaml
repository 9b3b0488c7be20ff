# yaml-language-server: $schema=../../backend/heapseg/schemas/scene.schema.json
format: heapseg-scene/1
name: paper-flats
description: Ten flexible flats stacked to three layers, a heap of flats only, for the paper's "the shake
  action failed to eliminate the ambiguities caused by configurations of flats".
random:
  count: 10
  mix: {flat: 1.0}
  flexible: true
  layers: 3
  spread: 0.85
  seed: 0
