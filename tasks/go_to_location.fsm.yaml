# The main demo: walk to the goal by joystick and stop within half a metre of it.
name: go_to_location
description: Walk toward the goal by joystick; success once within arrive_radius of it.
parameters:
  goal: [3.0, 4.0]        # metres, world frame
  walk_speed: 1.2         # m/s
  arrive_radius: 0.5      # m
tick: 0.1
timeout: 30.0
initial: walk
states:
  walk:
    directive:
      joystick: {velocity: walk_speed, heading: "heading_to(goal)"}
    transitions:
      - {to: arrived, guard: "distance_to(goal) < arrive_radius"}
      - {to: fell, guard: fallen}
  arrived:
    final: true
    success: true
  fell:
    final: true
