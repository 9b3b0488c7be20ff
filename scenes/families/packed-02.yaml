# yaml-language-server: $schema=../../backend/heapseg/schemas/scene.schema.json
format: heapseg-scene/1
name: packed-02
description: A tight 2 x 3 block of parcels, 1 mm apart in both directions; every box has a neighbour on at
  least two sides and none can be gripped across its width until the block is pushed apart.
objects:
  - {kind: parcel, size: [0.09, 0.07, 0.05], position: [-0.091, -0.0355, 0.0255], name: block-a1}
  - {kind: parcel, size: [0.09, 0.07, 0.05], position: [0.0, -0.0355, 0.0255], name: block-a2}
  - {kind: parcel, size: [0.09, 0.07, 0.05], position: [0.091, -0.0355, 0.0255], name: block-a3}
  - {kind: parcel, size: [0.09, 0.07, 0.05], position: [-0.091, 0.0355, 0.0255], name: block-b1}
  - {kind: parcel, size: [0.09, 0.07, 0.05], position: [0.0, 0.0355, 0.0255], name: block-b2}
  - {kind: parcel, size: [0.09, 0.07, 0.05], position: [0.091, 0.0355, 0.0255], name: block-b3}
