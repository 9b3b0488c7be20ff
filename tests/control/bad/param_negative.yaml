format: heapseg-strategy/1
name: bad
initial: START
params: {force_limit: -5}
transitions:
  - {from: START, action: look}
  - {from: '@scene', action: stop}
# expect-where: line 4, params.force_limit
# expect: must be > 0, got -5 (N, wrist force above which
