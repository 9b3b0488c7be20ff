# yaml-language-server: $schema=../backend/heapseg/schemas/scene.schema.json
format: heapseg-scene/1
name: porous
description: A heap with porous flats, which the suction tool cannot hold and the gripper cannot get under.
  The paper's strategy 1 fails to converge on such heaps.
objects:
  - {kind: flat, size: [0.22, 0.16, 0.004], position: [-0.08, 0.02], yaw: 10, porous: true, name: porous-flat-a}
  - {kind: flat, size: [0.18, 0.13, 0.003], position: [0.02, -0.04], yaw: -25, porous: true, name: porous-flat-b}
  - {kind: parcel, size: [0.10, 0.08, 0.05], position: [0.18, 0.08], yaw: 5, name: parcel-a}
  - {kind: flat, size: [0.16, 0.12, 0.004], position: [0.16, 0.06], yaw: 30, name: flat-c}
