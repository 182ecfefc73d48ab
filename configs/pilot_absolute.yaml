# Pilot (issue 4): absolute PD targets on a five-clip subset, 1 core, fixed wall-clock budget.
env:
  n_envs: 64
  nthread: 1
  clips: [Idle_Ready, WalkForward01, RunForward, TurnLeft90, Atk_SlashRight]
  bank_size: 128
  actions: {mode: absolute}
ppo: {steps_per_env: 64, minibatch: 2048}
run: {name: pilot_absolute, max_wall_s: 720, save_every: 10, eval_every: 5, eval_clips: 5, eval_steps: 120, torch_threads: 1}
