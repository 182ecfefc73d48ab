# Run toward the goal, stop at a distance from it, turn to face it, and slash down.
name: run_stop_slash
description: Run toward the goal, stop at stop_distance, face it and slash.
parameters:
  goal: [6.0, -2.0]
  run_speed: 3.0
  stop_distance: 1.5
  facing_tolerance: 0.3   # rad
tick: 0.1
timeout: 30.0
initial: run
states:
  run:
    directive:
      joystick: {velocity: run_speed, heading: "heading_to(goal)"}
    transitions:
      - {to: fell, guard: fallen}
      - {to: stop, guard: "distance_to(goal) < stop_distance"}
  stop:
    directive:
      joystick: {velocity: 0.0, heading: "heading_to(goal)"}
    transitions:
      - {to: fell, guard: fallen}
      - to: slash
        guard: "time_in_state >= 0.5 and abs(heading_error(heading_to(goal))) < facing_tolerance"
    timeout: 4.0
    on_timeout: slash      # slash anyway rather than stand there
  slash:
    directive: {clip: {name: Atk_SlashDown}}
    transitions:
      - {to: fell, guard: fallen}
      - {to: done, guard: clip_finished}
  done:
    final: true
    success: true
  fell:
    final: true
