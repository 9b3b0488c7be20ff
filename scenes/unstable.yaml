# yaml-language-server: $schema=../backend/heapseg/schemas/scene.schema.json
format: heapseg-scene/1
name: unstable
description: A tube lies across a flat in an overlapped heap; a roll may move when anything is touched.
objects:
  - {kind: flat, size: [0.24, 0.17, 0.005], position: [-0.05, 0.02], yaw: 0, name: flat-base}
  - {kind: tube, size: [0.22, 0.05], position: [-0.05, 0.03], yaw: 70, name: tube-top}
  - {kind: parcel, size: [0.11, 0.09, 0.05], position: [0.19, -0.08], yaw: 15, name: parcel-a}
  - {kind: flat, size: [0.13, 0.10, 0.004], position: [0.19, -0.06], yaw: -10, name: flat-top}
