# yaml-language-server: $schema=../../backend/heapseg/schemas/scene.schema.json
format: heapseg-scene/1
name: packed-04
description: A raft of four tubes side by side, 1 mm apart, on the tray floor, rolls that move when a
  neighbour is touched and leave no room for the jaws between them.
objects:
  - {kind: tube, size: [0.24, 0.05], position: [0.0, -0.0765, 0.0255], name: raft-a}
  - {kind: tube, size: [0.24, 0.05], position: [0.0, -0.0255, 0.0255], name: raft-b}
  - {kind: tube, size: [0.24, 0.05], position: [0.0, 0.0255, 0.0255], name: raft-c}
  - {kind: tube, size: [0.24, 0.05], position: [0.0, 0.0765, 0.0255], name: raft-d}
