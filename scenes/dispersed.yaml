# yaml-language-server: $schema=../backend/heapseg/schemas/scene.schema.json
format: heapseg-scene/1
name: dispersed
description: Five objects lying apart; a null On-Top-Of graph (vertices, no edges).
objects:
  - {kind: parcel, size: [0.12, 0.09, 0.06], position: [-0.17, 0.11], yaw: 10, name: parcel-a}
  - {kind: flat, size: [0.20, 0.14, 0.005], position: [0.12, 0.10], yaw: -15, name: flat-a}
  - {kind: tube, size: [0.24, 0.05], position: [-0.02, -0.13], yaw: 20, name: tube-a}
  - {kind: parcel, size: [0.09, 0.07, 0.05], position: [0.20, -0.12], yaw: 35, name: parcel-b}
  - {kind: flat, size: [0.14, 0.10, 0.004], position: [-0.16, -0.02], yaw: 80, name: flat-b}
