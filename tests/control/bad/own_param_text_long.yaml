format: heapseg-strategy/1
name: bad
initial: START
params: {label: yyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyy}
transitions:
  - {from: START, action: look}
  - {from: "@scene", action: stop}
# expect-where: line 4, params.label
# expect: too long: 100 characters, at most 64
