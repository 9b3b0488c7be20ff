# yaml-language-server: $schema=../backend/heapseg/schemas/scene.schema.json
format: heapseg-scene/1
name: mesh-trough
description: A user's object from a mesh file, a concave U-shaped trough (a bracket), holding a small parcel
  in its hollow. MuJoCo collides a mesh as its convex hull, so the trough is decomposed into convex parts.
objects:
  - {kind: mesh, file: meshes/trough.obj, scale: 1.0, class: parcel, mass: 0.3, position: [-0.05, 0.0, 0.03],
     name: trough}
  - {kind: parcel, size: [0.08, 0.07, 0.03], position: [-0.05, 0.0], name: parcel-in-trough}
  - {kind: flat, size: [0.18, 0.12, 0.004], position: [0.16, 0.05], yaw: 20, name: flat-a}
