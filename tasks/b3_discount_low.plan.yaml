# The paper's discount-factor demo (low discount): a small reward (1) at a near target and a
# large one (3) at a far target in about the same direction, from the same data as b1/b2
# (same actions and collection). A reward n decisions away is worth gamma^(n-1): with
# gamma = 0.5 the near 1 beats the far 3 once it is 2 or more decisions closer; with
# gamma = 0.99 the far 3 wins unless it is over 100 decisions further. Either target ends the
# episode. b3_discount_high.plan.yaml is this file with the other gamma.
name: b3_discount_low
description: "Near small reward vs far large reward, gamma 0.5: takes the near reward."
decision_period: 0.5            # s each chosen action is held
gamma: 0.5
actions:                        # directives; arguments are evaluated when the action is chosen
  walk: {joystick: {velocity: 1.0, heading: "heading"}}
  run: {joystick: {velocity: 2.0, heading: "heading"}}
  turn_left: {joystick: {velocity: 0.5, heading: "heading + pi / 4"}}
  turn_right: {joystick: {velocity: 0.5, heading: "heading - pi / 4"}}
  stand: {joystick: {velocity: 0.0, heading: "heading"}}
  swing:                        # a sword swing standing (upper body: the clip); pays and
    combine:                    # ends the episode only in c1/c2
      upper: {clip: {name: Standoff_Swing}}
      lower: {joystick: {velocity: 0.0, heading: "heading"}}
plan_actions: [walk, run, turn_left, turn_right, stand]   # not the swing: it pays in c1/c2 only
goals:
  near: {region: [[-4, 4], [-4, 4]], eval: [2.0, 1.0]}
  far: {region: [[-8, 8], [-8, 8]], eval: [6.0, 0.0]}
features:
  near_x: "local_x(near)"
  near_y: "local_y(near)"
  far_x: "local_x(far)"
  far_y: "local_y(far)"
  speed: speed
reward: "1.0 if distance_to(near) < 0.5 else (3.0 if distance_to(far) < 0.5 else 0.0)"
termination: "distance_to(near) < 0.5 or distance_to(far) < 0.5 or fallen"
dacmdp: {k: 5, C: 1.0, k_pi: 11, weighting: uniform, scale: diameter}
collection:                     # random actions, no goal; shared by every b*, c* task
  n_humanoids: 16
  episodes: 20
  steps: 40                     # decisions per episode
  seed: 0
  start: {position: [0.0, 0.0], heading: "uniform(-pi, pi)"}
  poses: [null]
relabel: {goals: 64, seed: 0}
evaluation:
  episodes: 10
  seed: 1000
  timeout: 20.0
  start: {position: [0.0, 0.0], heading: "uniform(-pi, pi)"}
  outcomes:                     # success: the behaviour this discount should produce
    reached_near: {when: "distance_to(near) < 0.5", success: true}
    reached_far: {when: "distance_to(far) < 0.5"}
    fell: {when: fallen}
  heatmap: {goal: far, x: [-8, 8], y: [-8, 8], resolution: 49}
