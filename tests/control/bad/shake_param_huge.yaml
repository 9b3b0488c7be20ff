format: heapseg-strategy/1
name: bad
initial: START
params: {shake_duration: 1000000000000}
transitions:
  - {from: START, action: look}
  - {from: "@scene", action: stop}
# expect-where: line 4, params.shake_duration
# expect: must be <= 10, got 1e+12
