format: heapseg-strategy/1
name: bad
initial: START
transitions:
  - {from: START, action: look}
  - {from: "@scene", action: stop}
  - {from: AMBIGUOUS, action: shake, args: {duration: .nan}}
# expect-where: line 7, transitions[2].args.duration
# expect: nan is not of type 'number'
