format: heapseg-strategy/1
name: bad
initial: START
states:
  EMPTY: scene
transitions:
  - {from: START, action: look}
  - {from: '@scene', action: pick}
  - {from: EMPTY, action: stop}
# expect-where: line 5, states.EMPTY
# expect: EMPTY is the goal: kind must be 'goal'
