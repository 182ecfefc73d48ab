# Patrol three waypoints, taunting at each. Each leg runs go_to_location.fsm.yaml as a
# sub-machine with its goal set to the waypoint; a leg that fails (a fall) fails the patrol.
name: patrol_taunt
description: Walk to each waypoint in turn (a go_to_location sub-machine) and taunt there.
parameters:
  wp_a: [3.0, 0.0]
  wp_b: [3.0, 3.0]
  wp_c: [0.0, 3.0]
variables:
  taunts: 0
tick: 0.1
timeout: 120.0
initial: leg_a
states:
  leg_a:
    machine: go_to_location.fsm.yaml
    with: {goal: wp_a}
    transitions:
      - {to: taunt_a, guard: "sub_done and sub_success"}
      - {to: failed, guard: sub_done}
  taunt_a:
    directive: {clip: {name: Taunt_Roar}}
    on_entry:
      - set: {taunts: "taunts + 1"}
      - log: "taunt {taunts} at {pos}"
    transitions:
      - {to: leg_b, guard: clip_finished}
  leg_b:
    machine: go_to_location.fsm.yaml
    with: {goal: wp_b}
    transitions:
      - {to: taunt_b, guard: "sub_done and sub_success"}
      - {to: failed, guard: sub_done}
  taunt_b:
    directive: {clip: {name: Taunt_PoundChest}}
    on_entry:
      - set: {taunts: "taunts + 1"}
      - log: "taunt {taunts} at {pos}"
    transitions:
      - {to: leg_c, guard: clip_finished}
  leg_c:
    machine: go_to_location.fsm.yaml
    with: {goal: wp_c}
    transitions:
      - {to: taunt_c, guard: "sub_done and sub_success"}
      - {to: failed, guard: sub_done}
  taunt_c:
    directive: {clip: {name: Taunt_ShieldKnock}}
    on_entry:
      - set: {taunts: "taunts + 1"}
      - log: "taunt {taunts} at {pos}"
    transitions:
      - {to: done, guard: clip_finished}
  done:
    final: true
    success: true
  failed:
    final: true
