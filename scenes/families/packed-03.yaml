# yaml-language-server: $schema=../../backend/heapseg/schemas/scene.schema.json
format: heapseg-scene/1
name: packed-03
description: A row of three parcels pressed against the far wall of the tray and against each other, with a
  fourth closing the row's end at the side wall; the wall denies the jaws the last side.
objects:
  - {kind: parcel, size: [0.12, 0.08, 0.07], position: [-0.10, 0.184, 0.0355], name: wall-a}
  - {kind: parcel, size: [0.12, 0.08, 0.07], position: [0.021, 0.184, 0.0355], name: wall-b}
  - {kind: parcel, size: [0.12, 0.08, 0.07], position: [0.142, 0.184, 0.0355], name: wall-c}
  - {kind: parcel, size: [0.08, 0.10, 0.05], position: [0.2435, 0.174, 0.0255], name: wall-end}
