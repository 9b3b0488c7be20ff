format: heapseg-strategy/1
name: bad
initial: START
transitions:
  - {from: START, action: look}
  - {from: '@scenes', action: pick}
# expect-where: line 6, transitions[1].from
# expect: unknown group '@scenes'
