# yaml-language-server: $schema=../backend/heapseg/schemas/scene.schema.json
format: heapseg-scene/1
name: flat-over-box
description: A thin flat lies on a smaller box and hides it from the range sensor. Vision sees one large box
  (the paper's case where machine vision alone is wrong); only the contact sensors can find the box.
objects:
  - {kind: parcel, size: [0.08, 0.06, 0.05], position: [0.0, 0.0, 0.025], name: hidden-box}
  - {kind: flat, size: [0.20, 0.15, 0.004], position: [0.0, 0.0], yaw: 8, name: covering-flat}
