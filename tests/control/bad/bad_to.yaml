format: heapseg-strategy/1
name: bad
initial: START
transitions:
  - {from: START, action: look}
  - {from: DISPERSED, action: look, to: [DISPERSED, unable_to_pick]}
# expect-where: line 6, transitions[1].to
# expect: look cannot lead to 'unable_to_pick'
