# yaml-language-server: $schema=../../backend/heapseg/schemas/scene.schema.json
format: heapseg-scene/1
name: cavity-01
description: A random mail heap of 12 objects, about a third with a cavity (an open box, so the jaws or the cup
  meet an empty inside).
random:
  count: 12
  mix: {parcel: 0.4, flat: 0.4, tube: 0.2}
  cavity: 0.3
  spread: 0.28
  flexible: true
  seed: 0
