# Figure 8A(2): crouch-walk toward the goal facing away from it while swinging the sword.
# Lower body: joystick with a low pelvis, moving toward the goal (direction) while facing
# the opposite way (heading = goal direction + pi). Upper body: a sword swing clip, restarted
# each time it finishes.
name: a2_crouch_walk_backwards
description: Crouch-walk toward the goal facing away from it while swinging the sword.
parameters:
  goal: [4.0, 2.0]
  walk_speed: 0.6
  crouch_height: 0.55
  arrive_radius: 0.6
tick: 0.1
timeout: 60.0
initial: crouch_swing
states:
  crouch_swing:
    directive:
      combine:
        upper: {clip: {name: Standoff_Swing}}
        lower:
          joystick:
            velocity: walk_speed
            direction: "heading_to(goal)"
            heading: "angle_wrap(heading_to(goal) + pi)"
            height: crouch_height
    transitions:
      - {to: arrived, guard: "distance_to(goal) < arrive_radius"}
      - {to: fell, guard: fallen}
      - {to: crouch_swing, guard: clip_finished}   # swing again
  arrived:
    final: true
    success: true
  fell:
    final: true
