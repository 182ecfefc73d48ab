name: b1_reach_goal
description: "Plan compiled by `mhc plan` from b1_reach_goal.plan.yaml: run with planning.fsm_bridge.registry_with_policy (policy file policy.npz). Walk to a goal anywhere within a few metres; the reward grows near it."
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
    - to: reached
      guard: "distance_to(goal) < 0.5"
    - {to: fell, guard: fallen}
    - to: decide
      guard: "time_in_state >= 0.5"
  reached:
    description: "outcome: distance_to(goal) < 0.5"
    final: true
    success: true
  fell:
    description: "outcome: fallen"
    final: true
