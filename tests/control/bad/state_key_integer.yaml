format: heapseg-strategy/1
name: bad
initial: START
states:
  1: start
transitions:
  - {from: START, action: look}
  - {from: "@scene", action: stop}
# expect-where: line 5, states.1
# expect: the key '1' is read as an integer, not as a name; quote it: '1'
