format: heapseg-strategy/1
name: bad
initial: START
transitions:
  - {from: START, action: look}
  - {from: EMPTY, action: stop
  - {from: DISPERSED, action: pick}
# expect-where: line 7, column 5
# expect: YAML syntax error
