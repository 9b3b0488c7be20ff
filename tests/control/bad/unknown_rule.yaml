format: heapseg-strategy/1
name: bad
initial: START
rules:
  no_repeats: true
transitions:
  - {from: START, action: look}
  - {from: '@scene', action: pick}
  - {from: EMPTY, action: stop}
# expect-where: line 5, rules.no_repeats
# expect: unknown rule 'no_repeats'; did you mean 'no_repeat'?
