format: heapseg-strategy/1
name: bad
initial: START
transitions:
  - {from: START, action: look}
  - {from: "@scene", action: stop}
  - {from: AMBIGUOUS, action: shake, args: {duration: 1.0e12}}
# expect-where: line 7, transitions[2].args.duration
# expect: must be <= 10, got 1e+12 (shake duration
