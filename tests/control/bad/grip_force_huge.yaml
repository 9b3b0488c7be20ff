format: heapseg-strategy/1
name: bad
initial: START
params: {grip_force: 1.0e300}
transitions:
  - {from: START, action: look}
  - {from: "@scene", action: stop}
# expect-where: line 4, params.grip_force
# expect: must be <= 600, got 1e+300
