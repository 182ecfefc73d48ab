# Figure 8A(2): crouch-walk toward the goal facing away from it while swinging the sword.
# Lower body: joystick with a low pelvis, moving toward the goal (direction) while facing
# the opposite way (heading = goal direction + pi). Upper body: the sword arm of a swing clip
# (mask sword_arm), restarted each time it finishes; the torso, head and shield arm are the
# controller's to balance with. With the clip's whole upper body the step-20c checkpoint fell 7
# times a 60-s episode and closed 2.4 m of 7.7 (0/20 arrived); with the sword arm alone it closes
# 5.0 m, at 0.21 m/s while moving, but still falls 8 times (1/20).
# As in A1, the controller turns far better standing than crouched and swinging, so it first
# turns its back to the goal standing, and turns again between two swings when it has drifted
# more than off_course off that heading. A fall is not the end: it gets up, stands
# (get_up_and_stand.fsm.yaml) and carries on. Of 230 falls in 120 runs (seeds 0-19, 100-119, ...,
# 500-519), 189 were stoops (the head sunk to the pelvis, the pelvis above 0.45 m throughout) and
# 135 came within 2 s of setting off. Ignoring stoops (29/40 runs against 33/40), crouching on the
# spot before setting off (25/40) or easing into the crouch and the speed over 1.2 s (89/120
# against 95/120) did no better than getting up from them. After a get-up, most set-offs fall
# again within 2 s (169 of 260 in 120 runs; from the start pose, 0 of 120; bench/fsm_setoffs.py):
# the stand it rises to is not steady. Holding it 0.5-1 s first (under idle, the rise joystick
# or an Idle_Battle catch-up), turning at the standing height, a 0.6 m crouch, backing off without
# the swing first, or, within 60 s, retrying a get-up that fails instead of ending, did no better
# either (docs/model_card.md, 'Session 14').
# Backing up crouched at ~0.2 m/s, a 10 m goal takes 50 s of walking alone, and each fall costs
# a get-up: with 120 s instead of 60, and the get-up tried again when it has not stood within
# its 10 s instead of giving up, 116 of 120 runs arrive (seeds 0-19 ... 500-519), 96 of them
# within 60 s (94/120 with the 60-s budget; docs/model_card.md, 'Session 15').
name: a2_crouch_walk_backwards
description: Crouch-walk toward the goal facing away from it while swinging the sword.
parameters:
  goal: [4.0, 2.0]
  walk_speed: 0.7         # m/s asked; it backs up at about 0.2 (0.6: 59/80 runs, 0.7: 63/80, 0.8: 30/40)
  crouch_height: 0.55
  arrive_radius: 0.5
  facing_tolerance: 0.3   # rad: back to the goal well enough to set off
  off_course: 1.0         # rad: between swings, turn away from the goal again beyond this
variables:
  falls: 0
tick: 0.1
timeout: 120.0
initial: turn_away
states:
  turn_away:
    directive:
      joystick: {velocity: 0.0, heading: "angle_wrap(heading_to(goal) + pi)"}
    transitions:
      - {to: arrived, guard: "distance_to(goal) < arrive_radius"}
      - to: crouch_swing
        guard: "time_in_state >= 0.3 and abs(heading_error(angle_wrap(heading_to(goal) + pi))) < facing_tolerance"
    timeout: 3.0
    on_timeout: crouch_swing   # set off anyway
  crouch_swing:
    directive:
      combine:
        upper: {clip: {name: Standoff_Swing, mask: sword_arm}}
        lower:
          joystick:
            velocity: walk_speed
            direction: "heading_to(goal)"
            heading: "angle_wrap(heading_to(goal) + pi)"
            height: crouch_height
    transitions:
      - {to: arrived, guard: "distance_to(goal) < arrive_radius"}
      - {to: get_up, guard: fallen}
      - {to: turn_away, guard: "clip_finished and abs(heading_error(angle_wrap(heading_to(goal) + pi))) > off_course"}
      - {to: crouch_swing, guard: clip_finished}   # swing again
  get_up:
    on_entry:
      - set: {falls: "falls + 1"}
      - log: "fell at t={time} (fall {falls}); getting up"
    machine: get_up_and_stand.fsm.yaml
    transitions:
      - {to: turn_away, guard: "sub_done and sub_success"}
      - {to: get_up_again, guard: sub_done}   # not up within the sub-machine's 10 s
  get_up_again:   # the same get-up, not another fall
    on_entry:
      - log: "not up at t={time}; getting up again"
    machine: get_up_and_stand.fsm.yaml
    transitions:
      - {to: turn_away, guard: "sub_done and sub_success"}
      - {to: get_up_again, guard: sub_done}
  arrived:
    final: true
    success: true
