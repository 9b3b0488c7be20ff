# Strategy 4 -- Tsikos & Bajcsy (1987), Fig. 9: "Strategy-4 Action Automaton (Look, Push_Partially_Visible,
# Pick, Push, Look, ...)".
#
# First displace the partially visible objects (rule 7: they hide the on-top-of relation), outermost first
# (rule 8); then pick top-most objects (rule 2); push what cannot be picked (rule 4); look again. Pushes of
# partially visible objects are bounded by a push budget. No shake.
#
# Convergence (heapseg verify): successful picks remove vertices; picks and pushes are bounded by rule 1 and
# the push budget; failures by the failure and action budgets, which stop.
#
# Where this departs from the paper (issue 11): a partially visible object is pushed first only when the
# planner expects the push to set it apart (separates: true); a push that could only shove the heap along
# moved its object 1 cm in 43 % of tries and separated it in 6 % (bench/manipulation.py, mail heaps, seeds
# 100-102). Otherwise the strategy picks, and pushes what cannot be picked (rule 4) as before.
# The planner expects no push of an object that something lies on to set it apart: what lies on it rides
# along (of the 88 pushes it planned as separating before it knew, most of them of partially visible
# objects, 22 % left the object apart; seeds 100-102). So in effect the strategy picks the top-most objects
# first and pushes what cannot be picked; the rule 7 transition stays, and the decision says why it does not
# fire ("something lies on it: a push carries that along").
format: heapseg-strategy/1
name: strategy-4
description: Look, Push_Partially_Visible, Pick, Push, Look (Fig. 9).
initial: START
goal: EMPTY
choice: priority
seed: 4

params:
  force_limit: 25.0          # N (strategy 1 raises these)
  torque_limit: 0.4          # N m, below the tool coupling's 0.9 N m: refusals, not losses
  collision_threshold: 10.0  # N
  push_distance: 0.06        # m, default push distance
  max_pushes: 12             # budget for pushing partially visible objects
  max_failures: 4            # consecutive pathological outcomes before giving up
  max_tool_retries: 2        # tool re-acquisitions allowed
  max_actions: 200           # action budget

rules:
  no_repeat: {enabled: true, x: 3, tolerance: 0.08}  # rule 1: the same object if within 8 cm (a nudged roll moves)
  topological_acquisition: true                      # rule 2
  displace_non_graspable: true                       # rule 4
  displace_partially_visible: true                   # rule 7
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

  # --- Look, Push_Partially_Visible, Pick, Push, Look ----------------------------------------------------------
  - from: "@scene"
    action: push
    args: {tool: auto, target: partially_visible, direction: outward, separates: true}
    when: partially_visible() > 0 and counters.pushes < params.max_pushes
    priority: 30
    note: displace the partially visible objects first (rule 7), outermost first (rule 8)
  - from: "@scene"
    action: pick
    args: {tool: auto, target: topmost}
    priority: 20
    note: pick the top-most graspable object (rules 2, 4)
  - from: "@scene"
    action: push
    args: {tool: auto, target: outermost, direction: outward}
    priority: 10
    note: nothing can be picked, push (rule 4)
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
  - from: [unable_to_pick, unable_to_reach_object, unable_to_push]
    action: pick
    args: {tool: auto, target: another}
    priority: 5
    note: try another object
  - from: [unable_to_pick, unable_to_reach_object, unable_to_push]
    action: look
    note: nothing else to do, look again
