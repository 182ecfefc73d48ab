# Curriculum step 60, session 26: step 58 (configs/stage1_distill_down_absolute.yaml) after a change
# to what counts as rising: the absolute mapping (actions.absolute_when_down) and the get-up teacher's
# root view (distill.down_view) now apply to a humanoid down only where its directive does not lie
# down itself at the coming step (actions.rising_rows: root height >= 0.5 m where given). Steps 58
# and 59 (this config before that rule, which narrowed every state down and then those whose
# window's root height reached 0.5 m) rose under a full Idle_Ready in 6 and 9 of 16 at snapshots 50
# and 75 (none before), but on the fall clips lay moving where the clip lies still (Fall_Backward: 144
# and 133 frames failed of 180 against the start's 101). Both were stopped by hand (iterations 62
# and 95); with the code as it is now, step 58's config runs as this one does.
extends: stage1_distill_down_absolute.yaml
run: {name: stage1_distill_down_up}  # ran as runs/stage1_distill_rise_up
