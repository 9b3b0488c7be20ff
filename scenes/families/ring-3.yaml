# yaml-language-server: $schema=../../backend/heapseg/schemas/scene.schema.json
format: heapseg-scene/1
name: ring-3
description: Three flexible flats in a ring of shingles, each with one end on the next (a on b, b on c, c on a),
  the paper's ambiguous configuration of flats (scenes/ambiguous.yaml is the same ring of rigid plates).
objects:
  # the sides of a triangle (circumradius 0.12 m), each flat overhanging its corners by 0.03 m and tilted by
  # atan(thickness / side) so that its rising end lies on the next flat's low end
  - {kind: flat, size: [0.268, 0.07, 0.005], position: [-0.0520, 0.0300, 0.0061], rpy: [0, -1.378, -120.00], flexible: true, name: flat-a}
  - {kind: flat, size: [0.268, 0.07, 0.005], position: [-0.0000, -0.0600, 0.0061], rpy: [0, -1.378, -0.00], flexible: true, name: flat-b}
  - {kind: flat, size: [0.268, 0.07, 0.005], position: [0.0520, 0.0300, 0.0061], rpy: [0, -1.378, 120.00], flexible: true, name: flat-c}
