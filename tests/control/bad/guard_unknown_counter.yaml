format: heapseg-strategy/1
name: bad
initial: START
transitions:
  - {from: START, action: look}
  - from: AMBIGUOUS
    action: shake
    when: counters.shake < 2
# expect-where: line 8, transitions[1].when
# expect: unknown counter 'shake'; did you mean 'shakes'?
