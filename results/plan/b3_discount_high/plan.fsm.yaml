name: b3_discount_high
description: "Plan compiled by `mhc plan` from b3_discount_high.plan.yaml: run with planning.fsm_bridge.registry_with_policy (policy file policy.npz). Near small reward vs far large reward, gamma 0.99: walks on to the far reward."
tick: 0.1
timeout: 20.0
parameters:
  near: [2.0, 1.0]
  far: [6.0, 0.0]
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
    description: "every 0.5 s the DAC-MDP policy (policy.npz) picks one of walk, run, turn_left, turn_right, stand from the features near_x, near_y, far_x, far_y, speed"
    directive:
      policy: {pos: at_pos, heading: at_heading, speed: at_speed, near: near, far: far}
    on_entry:
    - set: {at_pos: pos, at_heading: heading, at_speed: speed}
    transitions:
    - to: reached_near
      guard: "distance_to(near) < 0.5"
    - to: reached_far
      guard: "distance_to(far) < 0.5"
    - {to: fell, guard: fallen}
    - to: decide
      guard: "time_in_state >= 0.5"
  reached_near:
    description: "outcome: distance_to(near) < 0.5"
    final: true
  reached_far:
    description: "outcome: distance_to(far) < 0.5"
    final: true
    success: true
  fell:
    description: "outcome: fallen"
    final: true
