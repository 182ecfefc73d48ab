"""Masked Humanoid Controller core: motion data, directives, simulation, controller, executor."""
import os

# MuJoCo picks its GL backend when first imported; EGL runs headless (Mesa's software EGL on CPUs).
os.environ.setdefault("MUJOCO_GL", "egl")
# Torch's OpenMP workers spin for a while after each parallel region by default, on the cores MuJoCo's
# rollout threads step the physics on next: with 2 torch threads for the actor, `mhc bench env`'s
# policy step fell to 0.49 of physics (1 thread: 0.53); sleeping at once instead, 0.59. Read when
# torch first starts OpenMP, so only if this package is imported before torch.
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
