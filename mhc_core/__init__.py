"""Masked Humanoid Controller core: motion data, directives, simulation, controller, executor."""
import os

# MuJoCo picks its GL backend when first imported; EGL runs headless (Mesa's software EGL on CPUs).
os.environ.setdefault("MUJOCO_GL", "egl")
