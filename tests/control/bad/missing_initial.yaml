format: heapseg-strategy/1
name: bad
transitions:
  - {from: START, action: look}
  - {from: '@scene', action: pick}
  - {from: EMPTY, action: stop}
# expect-where: line 1
# expect: 'initial' is a required property
