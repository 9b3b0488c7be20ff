format: heapseg-strategy/1
name: bad
initial: START
params: &p {a: *p}
transitions:
  - {from: START, action: look}
  - {from: "@scene", action: stop}
# expect-where: line 4, column 16
# expect: the alias *p is inside the node it names
