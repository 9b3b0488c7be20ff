# Strategy 3 -- Tsikos & Bajcsy (1987), Fig. 8: "Strategy-3 Action Automaton (Look, Pick/Push, Look, ...)".
#
# Pick when possible (rule 3: acquisition has priority over displacement); push when the pick fails or the
# object is not graspable (rule 4); an ambiguous heap is shaken first, then pushed (rule 5: globally, then
# locally); an unstable heap is shaken (rule 6), then handled like an overlapped one.
#
# Where this departs from the paper's few words (issue 11): rules 5 and 6 count the shakes since a pick or
# push last changed the scene state (until_changed), so once shaking has failed to settle the heap, picks and
# pushes go on without a shake between them while the state stays the same. Counted in a row, every pick on a
# heap with a tube was followed by two more shakes (bench/manipulation.py, mail, packed and cavity heaps,
# seeds 100-102: 2.29 actions per object in a row, 1.40 with until_changed).
#
# Convergence (heapseg verify): successful picks remove vertices; picks and pushes are bounded by rule 1,
# shakes by rules 5 and 6; failures by the failure and action budgets, which stop.
format: heapseg-strategy/1
name: strategy-3
description: Look, Pick/Push, Look (Fig. 8). Pick when possible, push when not; shake ambiguous and unstable heaps.
initial: START
goal: EMPTY
choice: priority
seed: 3

params:
  force_limit: 25.0          # N (strategy 1 raises these)
  torque_limit: 0.4          # N m, below the tool coupling's 0.9 N m: refusals, not losses
  collision_threshold: 10.0  # N
  push_distance: 0.06        # m, default push distance
  shake_duration: 1.5        # s; no amplitude or frequency: the linear stage "in a vibration mode at
                             # maximum speed and acceleration" (the cell's stage limits)
  max_failures: 4            # consecutive pathological outcomes before giving up
  max_tool_retries: 2        # tool re-acquisitions allowed
  max_actions: 200           # action budget

rules:
  no_repeat: {enabled: true, x: 3, tolerance: 0.08}  # rule 1: the same object if within 8 cm (a nudged roll moves)
  topological_acquisition: true                      # rule 2
  acquisition_priority: true                         # rule 3
  displace_non_graspable: true                       # rule 4
  ambiguous_global_then_local: {enabled: true, max_shakes: 2, until_changed: true}   # rule 5
  unstable_global: {enabled: true, max_shakes: 2, until_changed: true}    # rule 6
  outermost_first: true                              # rule 8
  flats_by_suction: true                             # rule 9
  boxes_tubes_gripper_edges: true                    # rule 10

states:
  START: {kind: start, note: before the first Look}
  EMPTY: {kind: goal, note: no surface segments left}
  STOPPED: {kind: stopped, note: the run is over (fatal unless stopped at EMPTY)}
  sensor_damaged: {kind: pathological, note: fatal}
  unable_to_get_tool: {kind: pathological, note: fatal}
  tool_and_object_lost: pathological
  lost_tool: pathological
  lost_object_above_workspace: {kind: pathological, note: the object fell back onto the heap}
  lost_object_away_from_workspace: {kind: pathological, note: "the object is gone, counted lost"}
  unable_to_reach_object: pathological
  unable_to_pick: pathological
  unable_to_push: pathological

transitions:
  # --- Look, and stop at the goal -------------------------------------------------------------------------
  - {from: START, action: look, note: the first Look}
  - {from: EMPTY, action: stop, note: goal reached}

  # --- budgets: keep every run finite ------------------------------------------------------------------------
  - from: "@any"
    action: stop
    when: counters.actions >= params.max_actions
    priority: 100
    note: action budget spent
  - from: "@any"
    action: stop
    when: counters.failures >= params.max_failures
    priority: 90
    note: too many consecutive failures

  # --- Look, Pick/Push, Look -----------------------------------------------------------------------------------
  - from: [DISPERSED, OVERLAPPED, UNSTABLE]
    action: pick
    args: {tool: auto, target: topmost}
    priority: 10
    note: pick the top-most graspable object (rules 2, 4)
  - from: [DISPERSED, OVERLAPPED, UNSTABLE]
    action: push
    args: {tool: auto, target: outermost, direction: outward}
    priority: 5
    note: nothing graspable on top, displace it (rule 4; rule 3 keeps this below any pick)
  - from: [AMBIGUOUS, UNSTABLE]
    action: shake
    priority: 20
    note: shake first (rules 5 and 6, at most max_shakes in a row)
  - from: AMBIGUOUS
    action: push
    args: {tool: auto, target: outermost, direction: outward}
    priority: 10
    note: shaking did not resolve it, displace locally (rule 5)
  - from: "@scene"
    action: stop
    priority: -100
    note: nothing else is enabled

  # --- error recovery -----------------------------------------------------------------------------------------
  - {from: sensor_damaged, action: stop, note: fatal}
  - {from: unable_to_get_tool, action: stop, note: fatal}
  - from: [tool_and_object_lost, lost_tool]
    action: get_tool
    args: {tool: auto}
    when: counters.visits.lost_tool + counters.visits.tool_and_object_lost <= params.max_tool_retries
    priority: 10
    note: fetch the tool again (bounded)
  - from: [tool_and_object_lost, lost_tool]
    action: stop
    note: out of tool retries
  - {from: lost_object_above_workspace, action: look, note: it fell back; look again}
  - {from: lost_object_away_from_workspace, action: look, note: the object is gone (counted lost); look again}
  - from: unable_to_reach_object
    action: push
    args: {tool: auto, target: last, direction: inward}
    priority: 10
    note: push the object toward the centre, back into reach
  - from: unable_to_pick
    action: push
    args: {tool: auto, target: last}
    priority: 10
    note: rule 4, displace the object that could not be picked
  - from: unable_to_push
    action: pick
    args: {tool: auto, target: topmost}
    priority: 10
    note: the push failed, pick instead
  - from: unable_to_push
    action: shake
    when: counters.shakes < rules.ambiguous_global_then_local.max_shakes
    priority: 5
    note: nothing to pick, shake instead
  - from: [unable_to_pick, unable_to_reach_object, unable_to_push]
    action: look
    note: nothing else to do, look again
