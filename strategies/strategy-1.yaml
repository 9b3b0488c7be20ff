# Strategy 1 -- Tsikos & Bajcsy (1987), Fig. 6: "Strategy-1 Action Automaton (Look, Pick, Look, ...)".
#
# "The strategy does not use local displacement (push). The general idea is to look, pick the top-most
#  object, and look again. If the scene is ambiguous or unstable, it shakes the heap. If shaking fails, it
#  continues with the pick action." Picking in a cycle means picking objects that support others, so "the
#  sensor thresholds must be raised to enable the system to tolerate higher torques caused by picking objects
#  off the center of gravity": the params below are the high thresholds the runner reads.
#
# "If shaking fails": rules 5 and 6 count the shakes since a pick last changed the scene state
# (until_changed). Once two shakes have left the heap unstable, the picks go on without shaking between them
# while it stays so; a pick that changes the state lets the next instability be shaken again. Counted in a
# row instead, every pick on a heap with a tube was followed by two more shakes (bench/manipulation.py, mail,
# packed and cavity heaps, seeds 100-102: 1.91 actions per object in a row, 1.20 with until_changed).
#
# Convergence (heapseg verify): every successful pick removes a vertex; picks are bounded by rule 1, shakes by
# rules 5 and 6 (max_shakes), and every failure is bounded by the failure and action budgets, which stop.
format: heapseg-strategy/1
name: strategy-1
description: Look, Pick, Look (Fig. 6). No push; shake ambiguous or unstable heaps, then pick anyway.
initial: START
goal: EMPTY
choice: priority
seed: 1

params:
  force_limit: 45.0          # N, raised (strategies 2-4 use 25; the sensor is rated 60)
  torque_limit: 1.2          # N m, raised past the coupling's 0.9 (strategies 2-4 use 0.4; rated 1.5)
  collision_threshold: 20.0  # N, raised (strategies 2-4 use 10)
  shake_duration: 1.5        # s; no amplitude or frequency: the linear stage "in a vibration mode at
                             # maximum speed and acceleration" (the cell's stage limits)
  max_failures: 4            # consecutive pathological outcomes before giving up
  max_tool_retries: 2        # tool re-acquisitions allowed
  max_actions: 200           # action budget

rules:
  no_repeat: {enabled: true, x: 3, tolerance: 0.08}  # rule 1: the same object if within 8 cm (a nudged roll moves)
  topological_acquisition: true                      # rule 2: pick top-most first
  ambiguous_global_then_local: {enabled: true, max_shakes: 2, until_changed: true}   # rule 5 (the "local" step is a pick here)
  unstable_global: {enabled: true, max_shakes: 2, until_changed: true}    # rule 6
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

  # --- Look, Pick, Look ---------------------------------------------------------------------------------------
  - from: [DISPERSED, OVERLAPPED]
    action: pick
    args: {tool: auto, target: topmost}
    priority: 10
    note: pick the top-most object (rule 2), tool per rules 9 and 10
  - from: AMBIGUOUS
    action: shake
    when: counters.shakes_unchanged < rules.ambiguous_global_then_local.max_shakes
    priority: 20
    note: shake the heap first (rule 5)
  - from: UNSTABLE
    action: shake
    when: counters.shakes_unchanged < rules.unstable_global.max_shakes
    priority: 20
    note: shake the heap first (rule 6)
  - from: [AMBIGUOUS, UNSTABLE]
    action: pick
    args: {tool: auto, target: topmost}
    priority: 10
    note: shaking failed, pick anyway (in a cycle, from the top component of the condensation)
  - from: "@scene"
    action: pick
    args: {tool: auto, target: any}
    priority: 5
    note: no top-most target left (rule 1), pick another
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
  - from: unable_to_pick
    action: pick
    args: {tool: auto, target: topmost}
    priority: 10
    note: retry; rule 10 switches a failed gripper pick to suction, rule 1 bounds the retries
  - from: [unable_to_pick, unable_to_reach_object]
    action: pick
    args: {tool: auto, target: another}
    priority: 5
    note: pick another object
  - from: [unable_to_pick, unable_to_reach_object]
    action: look
    note: nothing else to pick, look again
