# yaml-language-server: $schema=../../backend/heapseg/schemas/scene.schema.json
format: heapseg-scene/1
name: porous-01
description: A random mail heap of 12 objects in which about a third are porous (the suction tool cannot hold
  them). The paper's strategy 1 fails to converge on such heaps.
random:
  count: 12
  mix: {parcel: 0.4, flat: 0.4, tube: 0.2}
  porous: 0.3
  spread: 0.28
  flexible: true
  seed: 0
