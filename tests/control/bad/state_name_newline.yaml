format: heapseg-strategy/1
name: bad
initial: START
states:
  "START\n": start
transitions:
  - {from: START, action: look}
  - {from: "@scene", action: stop}
# expect-where: line 4, states
# expect: 'START\n' is not a name
