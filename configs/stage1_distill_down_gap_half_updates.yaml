# Curriculum step 65, session 28: step 62 (configs/stage1_distill_down_gap.yaml) with half the
# minibatch steps per iteration (distill.updates 16 instead of 32; each iteration still adds 4,096
# labelled states to the 131,072 kept). The update was 4.0 of an iteration's 5.2 s (cProfile of
# step 62's config on the AVX512-BF16 EPYC): halving it should nearly double the samples per
# second. Whether DAgger learns as much per wall-clock second with half the regression per sample
# is what the run measures, against step 62's curve, rise and clip checks at equal wall time.
extends: stage1_distill_down_gap.yaml
distill: {updates: 16}
run: {name: stage1_distill_down_gap_half_updates}
