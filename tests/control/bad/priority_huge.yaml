format: heapseg-strategy/1
name: bad
initial: START
transitions:
  - {from: START, action: look, priority: 1.0e300}
  - {from: "@scene", action: stop}
# expect-where: line 5, transitions[0].priority
# expect: must be <= 1e+06, got 1e+300
