name: c1_swing_now
description: "Plan compiled by `mhc plan` from c1_swing_now.plan.yaml: run with planning.fsm_bridge.plan_catalog (the policy builder and policy_action; policy file policy.npz). Swing now (1, ends the episode) vs the goal (3), gamma 0.7: swings at once."
tick: 0.1
timeout: 20.0
parameters:
  goal: [3.0, 2.0]
variables:
  at_pos: [0.0, 0.0, 0.0]
  at_heading: 0.0
  at_speed: 0.0
  action: -1.0
start:
  position: [0.0, 0.0]
  heading: "uniform(-pi, pi)"
initial: decide
states:
  decide:
    description: "every 0.5 s the DAC-MDP policy (policy.npz) picks one of walk (0), run (1), turn_left (2), turn_right (3), stand (4), swing (5) from the features goal_x, goal_y, speed; 'action' holds its index"
    directive:
      policy: {action: action, pos: at_pos, heading: at_heading, speed: at_speed, goal: goal}
    on_entry:
    - set:
        at_pos: pos
        at_heading: heading
        at_speed: speed
        action: "policy_action(goal)"
    transitions:
    - to: swung_at_once
      guard: "action == 5 and time <= 0.5"
    - to: swung_later
      guard: "action == 5"
    - to: reached
      guard: "distance_to(goal) < 0.5"
    - {to: fell, guard: fallen}
    - to: decide
      guard: "time_in_state >= 0.5"
  swung_at_once:
    description: "outcome: action == swing and time <= 0.5"
    final: true
    success: true
  swung_later:
    description: "outcome: action == swing"
    final: true
  reached:
    description: "outcome: distance_to(goal) < 0.5"
    final: true
  fell:
    description: "outcome: fallen"
    final: true
