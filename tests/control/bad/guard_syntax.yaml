format: heapseg-strategy/1
name: bad
initial: START
transitions:
  - {from: START, action: look}
  - from: AMBIGUOUS
    action: shake
    when: counters.shakes <
# expect-where: line 8, transitions[1].when
# expect: bad guard 'counters.shakes <': unexpected 'end of guard'
