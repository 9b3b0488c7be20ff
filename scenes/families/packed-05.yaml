# yaml-language-server: $schema=../../backend/heapseg/schemas/scene.schema.json
format: heapseg-scene/1
name: packed-05
description: Two tight rows of parcels with a flat bridging them and a second flat on top of the first; the
  flats must come off first, then the rows pushed apart before their middle boxes can be gripped.
objects:
  - {kind: parcel, size: [0.09, 0.07, 0.05], position: [-0.091, -0.045, 0.0255], name: front-a}
  - {kind: parcel, size: [0.09, 0.07, 0.05], position: [0.0, -0.045, 0.0255], name: front-b}
  - {kind: parcel, size: [0.09, 0.07, 0.05], position: [0.091, -0.045, 0.0255], name: front-c}
  - {kind: parcel, size: [0.09, 0.07, 0.05], position: [-0.091, 0.045, 0.0255], name: back-a}
  - {kind: parcel, size: [0.09, 0.07, 0.05], position: [0.0, 0.045, 0.0255], name: back-b}
  - {kind: parcel, size: [0.09, 0.07, 0.05], position: [0.091, 0.045, 0.0255], name: back-c}
  - {kind: flat, size: [0.22, 0.16, 0.004], position: [-0.02, 0.0], yaw: 5, flexible: true, name: bridge-flat}
  - {kind: flat, size: [0.15, 0.11, 0.003], position: [0.03, 0.01], yaw: -20, flexible: true, name: top-flat}
