format: heapseg-strategy/1
name: bad
initial: START
states:
  unable_to_grab: pathological
transitions:
  - {from: START, action: look}
  - {from: '@scene', action: pick}
  - {from: EMPTY, action: stop}
# expect-where: line 5, states.unable_to_grab
# expect: unknown pathological state 'unable_to_grab'; did you mean 'unable_to_reach_object'?
