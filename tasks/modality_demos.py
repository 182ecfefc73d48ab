"""One video per modality (issue 6), from the shipped checkpoint and inputs the project makes itself.

    python tasks/modality_demos.py --out results/modalities [--seconds 4] [--checkpoint PATH]

Writes <modality>.mp4, <modality>_path.png and metrics.json (the run-directive numbers per modality).
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

from mhc_core.directives import builders as B
from mhc_core.directives import modalities as M
from mhc_core.evaluation.directive_metrics import directive_metrics
from mhc_core.executor import MHCExecutor
from mhc_core.render import RenderConfig, plot_topdown, render_trajectory


def directives(out: Path) -> dict:
    kp = M.synthesize_keypoints("WalkForward01", order="h36m17", occlude=("left_hand",))
    return {
        "mocap_clip": B.clip("Atk_SlashRight"),
        "joystick": B.joystick(velocity=0.8, heading=0.0),
        "combine_slash_walk": B.combine(upper=B.clip("Atk_SlashRight"), lower=B.joystick(0.6, 0.0)),
        "vr": M.vr_stream(M.synthesize_vr_stream("Taunt_Roar", out / "inputs" / "vr_stream.jsonl")),
        "video_keypoints": M.keypoints(*kp),
        "text_to_motion": M.kinematic_motion(M.synthesize_humanml3d("WalkForward01", out / "inputs" / "t2m_standin.npy")),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("results/modalities"))
    ap.add_argument("--seconds", type=float, default=4.0)
    ap.add_argument("--checkpoint", default=None)
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    results = {}
    for name, d in directives(args.out).items():
        ex = MHCExecutor(args.checkpoint, n=1, seed=0)
        ex.reset()
        ex.execute(d, min(args.seconds, d.duration))
        tr = ex.trajectories[0]
        results[name] = {"directive": d.label, **directive_metrics(ex, tr)}
        plot_topdown([tr], args.out / f"{name}_path.png", title=f"{name}: {d.label[:60]}")
        render_trajectory(ex.env.model, tr, args.out / f"{name}.mp4", RenderConfig(width=320, height=240))
        ex.close()
    (args.out / "metrics.json").write_text(json.dumps(results, indent=2))
    print(json.dumps({k: {m: v for m, v in r.items() if m in ("distance_m", "fallen_fraction")} for k, r in results.items()}))


if __name__ == "__main__":
    main()
