# Curriculum step 90, session 34: step 88's end (runs/stage2_tracker_both copied, wall 5,000 s) to 7,400 s,
# as step 89 (configs/stage2_tracker_long.yaml) but with two PPO epochs a batch instead of five. Profiled
# on the 2-core AVX2 EPYC (training paused), a 4096-sample iteration spent 0.7-0.8 s collecting and
# 1.5-1.9 s in PPO's five 4096-sample minibatch steps (0.31 s each, ~145 GFLOP/s: the two 1.8M-parameter
# towers are compute-bound). Two epochs should bring ~1.6x the samples an hour at 2/5 the gradient steps
# per sample: which moves an 87-clip tracker further in the same wall time is what the pair measures.
extends: stage2_tracker_both.yaml
ppo: {epochs: 2}
run: {name: stage2_tracker_epochs2, max_wall_s: 7400}
