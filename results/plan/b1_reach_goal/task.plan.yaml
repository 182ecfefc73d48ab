# The paper's first planning demo: reach a goal. The reward grows as the humanoid nears the
# goal and is 1 there; reaching it (or falling) ends the episode.
name: b1_reach_goal
description: Walk to a goal anywhere within a few metres; the reward grows near it.
decision_period: 0.5            # s each chosen action is held
gamma: 0.95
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
goals:                          # vec2 parameters; relabelled after collection
  goal: {region: [[-6, 6], [-6, 6]], eval: [3.0, 2.0]}
features:                       # the abstract state, in the humanoid's heading frame
  goal_x: "local_x(goal)"
  goal_y: "local_y(goal)"
  speed: speed
reward: "1.0 if distance_to(goal) < 0.5 else -0.02 * distance_to(goal)"   # of the next state
termination: "distance_to(goal) < 0.5 or fallen"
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
  outcomes:                     # final states of the compiled FSM, checked every tick
    reached: {when: "distance_to(goal) < 0.5", success: true}
    fell: {when: fallen}
  heatmap: {goal: goal, x: [-6, 6], y: [-6, 6], resolution: 49}
