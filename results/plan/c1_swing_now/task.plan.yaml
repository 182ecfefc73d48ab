# The paper's discount-factor demo with a sword swing (Figure 8B/8C), low discount: a swing
# pays 1 at once and ends the episode; the goal, 3.6 m away, pays 3 and also ends it (on the
# way b1's small pull toward it, -0.02 per metre left). Same actions and collection as every
# b* task, so one collected data set serves them all; only rewards, terminations and gamma
# differ. c2_goal_first.plan.yaml is this file with gamma 0.999 and its own outcomes.
#
# The arithmetic: the shipped controller (step 6) reaches the goal in 2.5-5.6 s in b1 and c2,
# 5-12 decisions of 0.5 s (median ~9). A reward n decisions away is worth gamma^(n-1): swinging
# now is worth 1; the goal at gamma 0.7 at best 3 * 0.7^4 = 0.72 (5 decisions), 3 * 0.7^8 = 0.17
# at the median, less the pull: < 1, so c1 swings at once. At gamma 0.999 it is worth
# 3 * 0.999^8 - 0.02 * 9 * ~1.8 m = 2.65 at the median: > 1, c2 walks to the goal first. Within
# ~1 m of the goal (2 decisions: 3 * 0.7 = 2.1) gamma 0.7 walks too; value.png shows the boundary.
# (gamma was 0.9 for the step-5 controller, which took 15-29 decisions: at 0.9 the step-6
# controller's goal is worth 3 * 0.9^8 = 1.29 at the median, and c1 swung at once in only 10 of 20.)
name: c1_swing_now
description: "Swing now (1, ends the episode) vs the goal (3), gamma 0.7: swings at once."
decision_period: 0.5            # s each chosen action is held
gamma: 0.7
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
goals:                          # vec2 parameters; relabelled after collection
  goal: {region: [[-6, 6], [-6, 6]], eval: [3.0, 2.0]}
features:                       # the abstract state, in the humanoid's heading frame
  goal_x: "local_x(goal)"
  goal_y: "local_y(goal)"
  speed: speed
# of the action taken and the next state
reward: "1.0 if action == swing else (3.0 if distance_to(goal) < 0.5 else -0.02 * distance_to(goal))"
termination: "action == swing or distance_to(goal) < 0.5 or fallen"
dacmdp: {k: 5, C: 1.0, k_pi: 11, weighting: uniform, scale: diameter}
collection:                     # random actions, no goal; shared by every b*, c* task
  n_humanoids: 16
  episodes: 20
  steps: 40                     # decisions per episode
  seed: 0
  start: {position: [0.0, 0.0], heading: "uniform(-pi, pi)"}
  poses: [null]
relabel: {goals: 32, seed: 0}
evaluation:
  episodes: 20                  # seeds 1000-1019
  seed: 1000
  timeout: 20.0
  start: {position: [0.0, 0.0], heading: "uniform(-pi, pi)"}
  outcomes:                     # checked every 0.1 s tick; `action` is the action being held
    # The first decision is taken at t = 0 and held until 0.5 s: a swing chosen there is
    # seen at the first tick (t = 0.1), one chosen at the second decision at t = 0.6.
    swung_at_once: {when: "action == swing and time <= 0.5", success: true}
    swung_later: {when: "action == swing"}
    reached: {when: "distance_to(goal) < 0.5"}
    fell: {when: fallen}
  heatmap: {goal: goal, x: [-6, 6], y: [-6, 6], resolution: 49}
