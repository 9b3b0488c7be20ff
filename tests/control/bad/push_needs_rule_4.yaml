format: heapseg-strategy/1
name: bad
initial: START
transitions:
  - {from: START, action: look}
  - {from: DISPERSED, action: pick}
  - {from: unable_to_pick, action: push}
# expect-where: line 7, transitions[2].from
# expect: needs rule displace_non_graspable
