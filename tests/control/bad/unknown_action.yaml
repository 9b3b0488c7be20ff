format: heapseg-strategy/1
name: bad
initial: START
transitions:
  - {from: START, action: look}
  - {from: DISPERSED, action: grab}
# expect-where: line 6, transitions[1].action
# expect: 'grab' is not one of
