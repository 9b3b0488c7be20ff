format: heapseg-strategy/1
name: bad
initial: STRAT
transitions:
  - {from: START, action: look}
  - {from: '@scene', action: stop}
# expect-where: line 3, initial
# expect: the initial state STRAT is not declared and no transition leaves it (did you mean START?)
