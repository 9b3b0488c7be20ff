format: heapseg-strategy/1
name: bad
initial: START
transitions:
  - {from: START, action: look}
  - {from: DISPERSED, action: pick, args: {tool: hammer}}
# expect-where: line 6, transitions[1].args.tool
# expect: 'hammer' is not one of
