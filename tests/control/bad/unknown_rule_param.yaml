format: heapseg-strategy/1
name: bad
initial: START
rules:
  no_repeat: {enabled: true, y: 3}
transitions:
  - {from: START, action: look}
  - {from: '@scene', action: pick}
  - {from: EMPTY, action: stop}
# expect-where: line 5, rules.no_repeat.y
# expect: unknown field 'y'
