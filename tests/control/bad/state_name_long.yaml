format: heapseg-strategy/1
name: bad
initial: START
states:
  Sxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx: start
transitions:
  - {from: START, action: look}
  - {from: "@scene", action: stop}
# expect-where: line 4, states
# expect: too long: 81 characters, at most 65
