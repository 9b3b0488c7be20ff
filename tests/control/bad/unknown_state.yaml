format: heapseg-strategy/1
name: bad
initial: START
transitions:
  - {from: START, action: look}
  - {from: OVERLAPED, action: pick}
# expect-where: line 6, transitions[1].from
# expect: unknown state 'OVERLAPED'; did you mean 'OVERLAPPED'?
