format: heapseg-strategy/1
name: bad
initial: START
transitions:
  - {from: START, action: look}
  - {from: EMPTY, action: stop}
  - {from: STOPPED, action: look}
# expect-where: line 7, transitions[2].from
# expect: STOPPED is a stopped state
