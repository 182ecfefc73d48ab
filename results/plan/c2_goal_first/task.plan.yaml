# The paper's discount-factor demo with a sword swing (Figure 8B/8C), high discount: a swing
# pays 1 at once and ends the episode; the goal, 3.6 m away, pays 3 and also ends it (on the
# way b1's small pull toward it, -0.02 per metre left). Same actions and collection as every
# b* task, so one collected data set serves them all; only rewards, terminations and gamma
# differ. c1_swing_now.plan.yaml is this file with gamma 0.7 and its own outcomes.
#
# The arithmetic: the shipped controller (step 6) reaches the goal in 2.5-5.6 s, 5-12 decisions
# of 0.5 s (median ~9). A reward n decisions away is worth gamma^(n-1): swinging now is worth 1;
# the goal at gamma 0.999 3 * 0.999^8 = 2.98 at the median, less the pull's 0.02 * 9 * ~1.8 m =
# 0.32: 2.65 > 1 (2.3 at 12 decisions), so c2 walks to the goal and never swings. At gamma 0.7
# it is worth at best 3 * 0.7^4 = 0.72 (5 decisions) less the pull: < 1, c1 swings at once.
name: c2_goal_first
description: "Swing now (1, ends the episode) vs the goal (3), gamma 0.999: walks to the goal first."
decision_period: 0.5            # s each chosen action is held
gamma: 0.999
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
  outcomes:                     # checked every 0.1 s tick, in order; `action`: the one held
    reached: {when: "distance_to(goal) < 0.5", success: true}   # before any swing
    swung: {when: "action == swing"}
    fell: {when: fallen}
  heatmap: {goal: goal, x: [-6, 6], y: [-6, 6], resolution: 49}
