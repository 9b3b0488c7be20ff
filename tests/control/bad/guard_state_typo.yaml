format: heapseg-strategy/1
name: bad
initial: START
transitions:
  - {from: START, action: look}
  - {from: '@scene', action: shake, when: "scene == 'AMBIGUOS'"}
# expect-where: line 6, transitions[1].when
# expect: unknown state 'AMBIGUOS'
