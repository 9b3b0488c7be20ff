format: heapseg-strategy/1
name: bad
initial: START
transition: []
transitions:
  - {from: START, action: look}
  - {from: '@scene', action: pick}
  - {from: EMPTY, action: stop}
# expect-where: line 4, transition
# expect: unknown field 'transition'; did you mean 'transitions'?
