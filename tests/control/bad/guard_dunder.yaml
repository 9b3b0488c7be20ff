format: heapseg-strategy/1
name: bad
initial: START
transitions:
  - {from: START, action: look}
  - from: AMBIGUOUS
    action: shake
    when: "__import__('os').system('echo pwned')"
# expect-where: line 8, transitions[1].when
# expect: names may not start with '_'
