# Figure 8A(1): walk to the goal while slashing, then fall down and get up.
# The lower body follows the joystick toward the goal while the upper body plays sword
# slashes, alternating right and left; at the goal the humanoid falls and gets back up.
# The controller turns far better standing than slashing (step-6 checkpoint, 20 goals 5-10 m
# away: 7/20 arrived when it started slashing at once, most failures circling near the start
# with the goal behind it), so it first faces the goal, and between two slashes faces it again
# when it has drifted more than off_course off it. A fall on the way is not the end: it
# gets up and faces the goal again (a get-up that fails ends the run; A2 tries it again); each
# of the step-6 checkpoint's 6 failures in 40 runs on an AVX2 EPYC had it lying 7-19 s under the
# slash-and-walk directive, which it does not rise from.
name: a1_slash_walk_fall
description: Walk to the goal while slashing, then fall down and get up.
parameters:
  goal: [5.0, 0.0]
  walk_speed: 1.0
  arrive_radius: 0.5
  facing_tolerance: 0.3   # rad: facing the goal well enough to set off
  off_course: 1.0         # rad: between slashes, face the goal again beyond this
variables:
  slashes: 0
  falls: 0
tick: 0.1
timeout: 45.0
initial: face_goal
states:
  face_goal:
    directive:
      joystick: {velocity: 0.0, heading: "heading_to(goal)"}
    transitions:
      - {to: fall, guard: "distance_to(goal) < arrive_radius"}
      - to: slash_right
        guard: "time_in_state >= 0.3 and abs(heading_error(heading_to(goal))) < facing_tolerance"
    timeout: 3.0
    on_timeout: slash_right   # set off anyway
  slash_right:
    directive:
      combine:
        upper: {clip: {name: Atk_SlashRight}}
        lower: {joystick: {velocity: walk_speed, heading: "heading_to(goal)"}}
    on_exit:
      - set: {slashes: "slashes + 1"}
    transitions:
      - {to: fall, guard: "distance_to(goal) < arrive_radius"}
      - {to: recover, guard: fallen}
      - {to: face_goal, guard: "clip_finished and abs(heading_error(heading_to(goal))) > off_course"}
      - {to: slash_left, guard: clip_finished}
  slash_left:
    directive:
      combine:
        upper: {clip: {name: Atk_SlashLeft}}
        lower: {joystick: {velocity: walk_speed, heading: "heading_to(goal)"}}
    on_exit:
      - set: {slashes: "slashes + 1"}
    transitions:
      - {to: fall, guard: "distance_to(goal) < arrive_radius"}
      - {to: recover, guard: fallen}
      - {to: face_goal, guard: "clip_finished and abs(heading_error(heading_to(goal))) > off_course"}
      - {to: slash_right, guard: clip_finished}
  recover:
    on_entry:
      - set: {falls: "falls + 1"}
      - log: "fell on the way at t={time} (fall {falls}); getting up"
    machine: get_up_and_stand.fsm.yaml
    transitions:
      - {to: face_goal, guard: "sub_done and sub_success"}
      - {to: failed, guard: sub_done}
  fall:
    on_entry:
      - log: "reached the goal after {slashes} slashes at t={time}; falling"
    directive: {clip: {name: Fall_Backward}}
    transitions:
      - {to: get_up, guard: fallen}
    timeout: 5.0            # the fall clip should have put it down by then
    on_timeout: failed
  get_up:
    machine: get_up_and_stand.fsm.yaml   # up again at the end means standing, not kneeling
    transitions:
      - {to: standing, guard: "sub_done and sub_success"}
      - {to: failed, guard: sub_done}
  standing:
    on_entry:
      - log: "back on its feet at t={time}"
    final: true
    success: true
  failed:
    final: true
