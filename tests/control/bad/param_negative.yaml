format: heapseg-strategy/1
name: bad
initial: START
params: {force_limit: -5}
transitions:
  - {from: START, action: look}
  - {from: '@scene', action: stop}
# expect-where: line 4, params.force_limit
# expect: -5 is less than or equal to the minimum of 0
