format: heapseg-strategy/1
name: bad
initial: START
transitions:
  - {from: START, action: look}
  - {from: AMBIGUOUS, action: shake, args: {target: topmost}}
# expect-where: line 6, transitions[1].args.target
# expect: unknown argument 'target'
