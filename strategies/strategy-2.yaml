# Strategy 2 -- Tsikos & Bajcsy (1987), Fig. 7: "Strategy-2 Action Automaton (Look, Push_Until_Dispersed,
# Pick, Look)".
#
# Local displacement first: while the heap is overlapped, ambiguous or unstable, push objects outward, the
# outermost first (rule 8), until the scene is DISPERSED; then pick the dispersed objects one by one in
# topological order (rule 2), and look again. Pushes are bounded by a push budget (and rule 1); when the budget
# is spent, or a push fails, the strategy picks top-most objects instead. No shake.
#
# Convergence (heapseg verify): successful picks remove vertices; picks and pushes are bounded by rule 1 and
# the push budget; failures by the failure and action budgets, which stop.
#
# Where this departs from the paper's few words on strategy 2 (issue 11):
# - "Push until dispersed" pushes the objects that lie on others (target: on_top, outermost first by rule 8):
#   a dispersed scene is a null digraph, and pushing an object that lies on nothing removes no edge. The
#   push planner slides each one off what it lies on and clear of its neighbours.
# - Only pushes the planner expects to set the object apart are made (separates: true): a push that can only
#   shove the heap along, or leaves the object on what it lay on, moved its object 1 cm in 39 % of tries and
#   separated it in 2 % (bench/manipulation.py, mail heaps, seeds 100-102). With none, the strategy picks.
# - After the push budget, an object nothing can pick (rule 4: no feasible grasp or seal) is still pushed,
#   and when rule 1 forbids the only top-most target, another object is picked: the strategy does not stop
#   while some object can be taken or moved.
format: heapseg-strategy/1
name: strategy-2
description: Look, Push_Until_Dispersed, Pick, Look (Fig. 7). Push outermost first until dispersed, then pick.
initial: START
goal: EMPTY
choice: priority
seed: 2

params:
  force_limit: 25.0          # N (strategy 1 raises these)
  torque_limit: 0.4          # N m, below the tool coupling's 0.9 N m: refusals, not losses
  collision_threshold: 10.0  # N
  push_distance: 0.06        # m, default push distance
  max_pushes: 12             # push budget before picking regardless
  max_failures: 4            # consecutive pathological outcomes before giving up
  max_tool_retries: 2        # tool re-acquisitions allowed
  max_actions: 200           # action budget

rules:
  no_repeat: {enabled: true, x: 3, tolerance: 0.08}  # rule 1: the same object if within 8 cm (a nudged roll moves)
  topological_acquisition: true                      # rule 2
  displace_non_graspable: true                       # rule 4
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

  # --- Look, Push_Until_Dispersed, Pick, Look ----------------------------------------------------------------
  - from: [OVERLAPPED, AMBIGUOUS, UNSTABLE]
    action: push
    args: {tool: auto, target: on_top, direction: outward, separates: true}
    when: counters.pushes < params.max_pushes
    priority: 20
    note: push until dispersed, what lies on others and a push can set apart, outermost first (rule 8)
  - from: [OVERLAPPED, AMBIGUOUS, UNSTABLE]
    action: pick
    args: {tool: auto, target: topmost}
    priority: 10
    note: push budget spent (or nothing can be pushed apart), pick the top-most object
  - from: [OVERLAPPED, AMBIGUOUS, UNSTABLE]
    action: push
    args: {tool: auto, target: topmost, direction: outward}
    priority: 5
    note: nothing on top can be picked (rule 4), displace it (past the push budget)
  - from: DISPERSED
    action: pick
    args: {tool: auto, target: any}
    priority: 10
    note: dispersed, pick objects one by one (rule 2 order)
  - from: DISPERSED
    action: push
    args: {tool: auto, target: any, direction: outward}
    priority: 5
    note: nothing graspable is left (rule 4), displace it (a plate hiding a box looks like one wide box)
  - from: "@scene"
    action: pick
    args: {tool: auto, target: another}
    priority: 3
    note: rule 1 forbids the only top-most target and nothing can be pushed, pick another object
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
