format: heapseg-strategy/1
name: bad
initial: START
params: {max_shakes: 2}
transitions:
  - {from: START, action: look}
  - from: AMBIGUOUS
    action: shake
    when: counters.shakes < params.max_shake
# expect-where: line 9, transitions[1].when
# expect: unknown param 'max_shake'
