# yaml-language-server: $schema=../../backend/heapseg/schemas/scene.schema.json
format: heapseg-scene/1
name: ring-4
description: Four flexible flats in a ring of shingles around a square, each with its rising end on the next
  one's low end (a on b on c on d on a), a directed cycle of four.
objects:
  # the sides of a 0.20 m square, each flat overhanging its corners by 0.03 m and tilted by
  # atan(thickness / side) so that its rising end lies on the next flat's low end
  - {kind: flat, size: [0.26, 0.08, 0.005], position: [0.0, -0.1, 0.0061], rpy: [0, -1.432, 0], flexible: true, name: flat-a}
  - {kind: flat, size: [0.26, 0.08, 0.005], position: [0.1, 0.0, 0.0061], rpy: [0, -1.432, 90], flexible: true, name: flat-b}
  - {kind: flat, size: [0.26, 0.08, 0.005], position: [0.0, 0.1, 0.0061], rpy: [0, -1.432, 180], flexible: true, name: flat-c}
  - {kind: flat, size: [0.26, 0.08, 0.005], position: [-0.1, 0.0, 0.0061], rpy: [0, -1.432, -90], flexible: true, name: flat-d}
