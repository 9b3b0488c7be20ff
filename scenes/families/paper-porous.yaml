# yaml-language-server: $schema=../../backend/heapseg/schemas/scene.schema.json
format: heapseg-scene/1
name: paper-porous
description: The paper's heap (families/paper.yaml) with about a third of its objects porous, so the suction
  tool cannot hold them; the paper's strategy 1 "failed to converge when the heap contained porous objects".
random:
  count: 15
  mix: {parcel: 0.3, flat: 0.6, tube: 0.1}
  porous: 0.3
  flexible: true
  layers: 5
  spread: 0.85
  seed: 0
