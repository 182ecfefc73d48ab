"""What machine a result was measured on. A seeded run repeats exactly on one CPU kind, not across
kinds (numpy's and torch's SIMD code paths differ in the last bits, and a balancing humanoid
amplifies that within seconds), so every results file says which CPU made it."""
from __future__ import annotations

import functools
import os
import platform
from importlib import metadata


@functools.cache
def describe() -> dict:
    out = {"cpu": _cpu_model(), "cpus": usable_cpus(), "python": platform.python_version()}
    for package in ("torch", "mujoco", "numpy"):
        try:
            out[package] = metadata.version(package)
        except metadata.PackageNotFoundError:
            out[package] = None
    if out["torch"]:
        import torch

        from mhc_core.training.networks import native_bf16

        out.update(torch_cpu_capability=torch.backends.cpu.get_cpu_capability(), native_bf16=native_bf16())
    return out


def usable_cpus() -> int:
    """The cores this process may run on (its affinity), else the machine's."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)


def _cpu_model() -> str:
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()
