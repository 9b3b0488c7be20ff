# yaml-language-server: $schema=../backend/heapseg/schemas/scene.schema.json
format: heapseg-scene/1
name: empty
description: An empty tray. The goal state, as the sensor sees it.
objects: []
