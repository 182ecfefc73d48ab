name: b2_avoid_goal
description: "Plan compiled by `mhc plan` from b2_avoid_goal.plan.yaml: run with planning.fsm_bridge.registry_with_policy (policy file policy.npz). Keep away from the goal; b1's reward negated, b1's data."
tick: 0.1
timeout: 20.0
parameters:
  goal: [3.0, 2.0]
variables:
  at_pos: [0.0, 0.0, 0.0]
  at_heading: 0.0
  at_speed: 0.0
start:
  position: [0.0, 0.0]
  heading: "uniform(-pi, pi)"
initial: decide
states:
  decide:
    description: "every 0.5 s the DAC-MDP policy (policy.npz) picks one of walk, run, turn_left, turn_right, stand from the features goal_x, goal_y, speed"
    directive:
      policy: {pos: at_pos, heading: at_heading, speed: at_speed, goal: goal}
    on_entry:
    - set: {at_pos: pos, at_heading: heading, at_speed: speed}
    transitions:
    - to: caught
      guard: "distance_to(goal) < 0.5"
    - {to: fell, guard: fallen}
    - to: kept_away
      guard: "time >= 15"
    - to: decide
      guard: "time_in_state >= 0.5"
  caught:
    description: "outcome: distance_to(goal) < 0.5"
    final: true
  fell:
    description: "outcome: fallen"
    final: true
  kept_away:
    description: "outcome: time >= 15"
    final: true
    success: true
