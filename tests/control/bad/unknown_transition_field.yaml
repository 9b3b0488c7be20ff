format: heapseg-strategy/1
name: bad
initial: START
transitions:
  - {from: START, action: look}
  - {from: DISPERSED, action: pick, guard: 'true'}
# expect-where: line 6, transitions[1].guard
# expect: unknown field 'guard'
