# Get up from the ground and stand: the sub-machine A1 and A2 run after a fall.
# Off the ground is not standing. Under `idle` (a joystick at the data's standing height,
# 0.726 m) the checkpoint of sessions 12-21 left the ground within a second or two but then often
# settled crouched, the pelvis near 0.56 m, and stays there: 10 of A1's 20 seeded runs timed out
# so in get_up. Once it is off the ground, a joystick asking for the pelvis higher than standing
# (rise_height) makes it stand up the rest of the way: A1 18/20 (from 8/20); run on its own from
# a dropped pose, it stands in 36 of 40 runs (29/40 with rise_height at 0.726). If it goes down
# again meanwhile, it is left to `idle` to get off the ground again; staying in stand_up instead
# did worse (A1 31/40 runs against 36/40), and so did a catch-up to Idle_Ready (A1 1/20) or
# settle 0.5 s or 2 s and rise_height 1.0 (A2 30, 27 and 29 of 40 runs against 33).
# The checkpoint shipped in session 23 stands under the plain directive too (its DAgger had a get-up
# teacher): 19 and 20 of 20 on seeds 0 and 100 with rise_height at 0.726, 20 and 20 as written.
name: get_up_and_stand
description: Get up after a fall and stand; succeeds once the pelvis is above stand_pelvis.
parameters:
  stand_pelvis: 0.7     # m: standing, the pelvis above this (env.GOT_UP_PELVIS)
  rise_height: 0.9      # m: the pelvis height asked for to stand up from a crouch
  settle: 1.0           # s: in get_off_the_ground (time down included) before it is asked to stand up
start: {pose: fallen}   # run on its own, a get-up trial from a dropped pose (unused as a sub-machine)
tick: 0.1
timeout: 10.0
initial: get_off_the_ground
states:
  get_off_the_ground:
    directive: idle         # MHC recovers by itself once down
    transitions:
      - {to: standing, guard: "not fallen and pos[2] > stand_pelvis"}
      - {to: stand_up, guard: "not fallen and time_in_state > settle"}
  stand_up:
    directive: {joystick: {velocity: 0.0, heading: heading, height: rise_height}}
    transitions:
      - {to: standing, guard: "not fallen and pos[2] > stand_pelvis"}
      - {to: get_off_the_ground, guard: fallen}
  standing:
    final: true
    success: true
