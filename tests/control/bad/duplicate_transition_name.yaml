format: heapseg-strategy/1
name: bad
initial: START
transitions:
  - {from: START, action: look, name: first look}
  - {from: EMPTY, action: stop, name: done}
  - {from: "@scene", action: pick, name: first look}
# expect-where: line 7, transitions[2].name
# expect: transition name 'first look' is used twice (first at transitions[0], line 5)
