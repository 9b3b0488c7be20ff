# yaml-language-server: $schema=../../backend/heapseg/schemas/scene.schema.json
format: heapseg-scene/1
name: packed-01
description: Four parcels side by side in a row, 1 mm apart, so no jaw fits between them; only the two ends
  can be gripped, and only after the row is pushed apart can the middle ones be.
objects:
  - {kind: parcel, size: [0.10, 0.08, 0.06], position: [-0.1515, 0.0, 0.0305], name: row-a}
  - {kind: parcel, size: [0.10, 0.08, 0.06], position: [-0.0505, 0.0, 0.0305], name: row-b}
  - {kind: parcel, size: [0.10, 0.08, 0.06], position: [0.0505, 0.0, 0.0305], name: row-c}
  - {kind: parcel, size: [0.10, 0.08, 0.06], position: [0.1515, 0.0, 0.0305], name: row-d}
