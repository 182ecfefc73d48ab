"""The physics: the MuJoCo character, PD control, the batched environment."""
