format: heapseg-strategy/1
name: bad
initial: START
transitions:
  - {from: EMPTY, action: stop}
  - {from: STOPPED, action: look}
# expect-where: line 6, transitions[1].from
# expect: STOPPED is a stopped state
