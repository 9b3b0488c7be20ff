format: heapseg-strategy/1
name: bad
initial: START
name: again
transitions:
  - {from: START, action: look}
  - {from: '@scene', action: pick}
  - {from: EMPTY, action: stop}
# expect-where: line 4, name
# expect: duplicate key 'name'
