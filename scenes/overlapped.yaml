# yaml-language-server: $schema=../backend/heapseg/schemas/scene.schema.json
format: heapseg-scene/1
name: overlapped
description: A parcel on a flat, and a flat on a parcel beside it; no cycles and no tubes.
objects:
  - {kind: flat, size: [0.26, 0.18, 0.005], position: [-0.10, 0.0], yaw: 5, name: flat-base}
  - {kind: parcel, size: [0.10, 0.08, 0.05], position: [-0.11, 0.0], yaw: 20, name: parcel-top}
  - {kind: parcel, size: [0.12, 0.10, 0.06], position: [0.17, 0.0], yaw: 0, name: parcel-base}
  - {kind: flat, size: [0.14, 0.12, 0.004], position: [0.17, 0.03], yaw: 10, name: flat-top}
