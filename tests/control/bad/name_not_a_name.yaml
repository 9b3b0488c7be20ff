format: heapseg-strategy/1
name: ../my strategy
initial: START
transitions:
  - {from: START, action: look}
  - {from: "@scene", action: stop}
# expect-where: line 2, name
# expect: '../my strategy' is not a name
