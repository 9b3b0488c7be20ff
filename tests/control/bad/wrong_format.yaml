format: heapseg-strategy/2
name: bad
initial: START
transitions:
  - {from: START, action: look}
  - {from: '@scene', action: pick}
  - {from: EMPTY, action: stop}
# expect-where: line 1, format
# expect: format must be 'heapseg-strategy/1'
