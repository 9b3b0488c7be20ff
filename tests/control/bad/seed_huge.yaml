format: heapseg-strategy/1
name: bad
initial: START
seed: 4294967296
transitions:
  - {from: START, action: look}
  - {from: "@scene", action: stop}
# expect-where: line 4, seed
# expect: must be <= 2.14748e+09, got 4.29497e+09
