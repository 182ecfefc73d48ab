"""What every notebook starts with: the repository root, the checkpoint, small CI settings,
an output folder, one torch thread (one humanoid: more threads only wait for each other)."""
from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from mhc_core.paths import REPO_ROOT


@dataclass(frozen=True)
class NotebookContext:
    root: Path
    checkpoint: str
    small: bool  # MHC_NOTEBOOK_SMALL=1: short runs for CI
    out: Path


def notebook_context(name: str) -> NotebookContext:
    import torch

    os.chdir(REPO_ROOT)
    torch.set_num_threads(1)
    ctx = NotebookContext(REPO_ROOT, os.environ.get("MHC_CHECKPOINT", "checkpoints/mhc_policy.pt"),
                          os.environ.get("MHC_NOTEBOOK_SMALL") == "1", REPO_ROOT / "out" / "notebooks" / name)
    ctx.out.mkdir(parents=True, exist_ok=True)
    print(f"repository: {ctx.root}\ncheckpoint: {ctx.checkpoint}\nsmall settings: {ctx.small}\noutputs: {ctx.out}")
    return ctx
