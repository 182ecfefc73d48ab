"""results/eval/REPORT.md: our numbers beside the paper's Table 1, Figure 6 as plots, and videos of
the best and worst episode of each suite."""
from __future__ import annotations

import json
import re
import time
from pathlib import Path

import numpy as np

from mhc_core.evaluation.suites import CHANNEL_MASKS, JOINT_FRACTIONS, SUITES, TABLE1_SUITES, joint_group

# The paper's Table 1 (Reallusion, 87 clips): (E_mpjpe mm, success) per suite.
PAPER_TABLE1 = {
    "MHC (paper)": {"imitation": (51.05, 0.92), "catchup": (59.24, 0.89), "combine": (95.09, 0.48)},
    "ASE (paper)": {"imitation": (123.51, 0.60), "catchup": (125.96, 0.55), "combine": (210.75, 0.17)},
}
SUITE_TITLES = {"imitation": "Imitation", "catchup": "Catch-up", "combine": "Combine",
                "complete-channels": "Complete (channels)", "complete-joints": "Complete (joints)",
                "heldout": "Held-out (M_ASE stand-in)"}


def load_results(d: Path) -> dict[str, dict[str, dict]]:
    """{controller tag: {suite: result}}; tag '' is our policy, '-pd' the PD baseline."""
    out: dict[str, dict[str, dict]] = {}
    for p in sorted(Path(d).glob("*.json")):
        try:
            r = json.loads(p.read_text())
        except json.JSONDecodeError:
            continue
        if not isinstance(r, dict) or r.get("suite") not in SUITES or "controller" not in r:
            continue
        tag = "" if r["controller"]["kind"] == "policy" else f"-{r['controller']['name']}"
        if p.stem != f"{r['suite']}{tag}":
            continue
        out.setdefault(tag, {})[r["suite"]] = r
    return out


def controller_label(tag: str, results: dict[str, dict]) -> str:
    if tag == "":
        r = next(iter(results.values()))
        c = r["controller"]
        # a checkpoint records the samples of the run that saved it, not of the runs it was started from
        extra = f", {c['samples'] / 1e6:.1f}M samples in its last run" if c.get("samples") else ""
        return f"Ours ({Path(c['name']).parent.name}/{Path(c['name']).name}{extra})"
    return f"{tag[1:].upper()} baseline (no policy)"


def short_label(label: str) -> str:
    """RL_Avatar_Atk_SlashRight_Motion[0:58]+... -> Atk_SlashRight[0:58]+..."""
    return re.sub(r"RL_Avatar_|_Motion", "", label)


def _md(text: str) -> str:
    return text.replace("|", "\\|")


def _fmt(v, spec: str) -> str:
    return "-" if v is None else format(v, spec)


def table1(res) -> list[str]:
    """Table 1 as markdown lines: the paper's rows, then ours (REPORT.md and notebook 05)."""
    head = "| Method | " + " | ".join(f"{SUITE_TITLES[s]} MPJPE (mm) | {SUITE_TITLES[s]} success" for s in TABLE1_SUITES) + " |"
    lines = [head, "|" + "---|" * (1 + 2 * len(TABLE1_SUITES))]
    for name, row in PAPER_TABLE1.items():
        lines.append(f"| {name} | " + " | ".join(f"{row[s][0]:.2f} | {row[s][1]:.2f}" for s in TABLE1_SUITES) + " |")
    for tag in sorted(res):
        cells = []
        for s in TABLE1_SUITES:
            r = res[tag].get(s)
            cells += [_fmt(r and r["mpjpe_mm"], ".2f"), _fmt(r and r["success"], ".2f")]
        lines.append(f"| **{controller_label(tag, res[tag])}** | " + " | ".join(cells) + " |")
    return lines


def _all_suites(res) -> list[str]:
    lines = ["| Suite | Controller | Episodes | MPJPE (mm) | MPJPE, successful (mm) | Success | Global (mm) | "
             "Root vel. err (m/s) | Jitter (m/s^3; reference) | Fallen frames | Wall (s) |",
             "|" + "---|" * 11]
    for s in SUITES:
        for tag in sorted(res):
            r = res[tag].get(s)
            if r is None:
                continue
            lines.append(f"| {SUITE_TITLES[s]} | {controller_label(tag, res[tag])} | {r['episodes']} | {r['mpjpe_mm']:.1f} | "
                         f"{_fmt(r['mpjpe_mm_successful'], '.1f')} | {r['success']:.3f} | {r['global_mm']:.1f} | "
                         f"{r['root_vel_error']:.3f} | {r['jitter']:.0f} ({r['ref_jitter']:.0f}) | "
                         f"{r['fallen_fraction']:.3f} | {r['wall_s']:.1f} |")
    return lines


def _group_table(res, suite: str, groups: list[str], title: str) -> list[str]:
    rows = [(tag, res[tag][suite]) for tag in sorted(res) if suite in res[tag]]
    if not rows:
        return [f"(no {suite} results)"]
    lines = [f"| {title} | " + " | ".join(f"{controller_label(t, res[t])} MPJPE (mm) | success" for t, _ in rows) + " |",
             "|" + "---|" * (1 + 2 * len(rows))]
    for g in groups:
        cells = []
        for _, r in rows:
            v = r["groups"].get(g)
            cells += [_fmt(v and v["mpjpe_mm"], ".1f"), _fmt(v and v["success"], ".3f")]
        lines.append(f"| {g} | " + " | ".join(cells) + " |")
    return lines


def _feasibility_table(res, suite: str = "imitation") -> list[str]:
    """`suite`'s clips split by whether their centre of mass ever outruns a free fall
    (motion/feasibility.py): a physical humanoid lags such a clip whatever its controller."""
    from mhc_core.motion.feasibility import library_feasibility
    from mhc_core.motion.library import load_library

    rows = [(tag, res[tag][suite]) for tag in sorted(res) if suite in res[tag]]
    if not rows:
        return [f"(no {suite} results)"]
    clips = library_feasibility(load_library())
    feasible = {name: f.feasible for name, f in clips.items()}
    tolerance_cm = 100 * next(iter(clips.values())).tolerance_m
    lines = ["| Clips | " + " | ".join(f"{controller_label(t, res[t])} MPJPE (mm) | success" for t, _ in rows) + " |",
             "|" + "---|" * (1 + 2 * len(rows))]
    for title, want in ((f"a body can follow (CoM within {tolerance_cm:.0f} cm of free fall)", True),
                        ("falling faster than free fall", False)):
        cells, n = [], 0
        for _, r in rows:
            cases = [c for c in r["cases"] if feasible.get(c["case"]) is want]
            n = len(cases)
            cells += [_fmt(np.mean([c["mpjpe_mm"] for c in cases]) if cases else None, ".1f"),
                      _fmt(np.mean([c["success"] for c in cases]) if cases else None, ".3f")]
        lines.append(f"| {title}: {n} | " + " | ".join(cells) + " |")
    return lines


def _figure6(res, d: Path) -> list[str]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    made = []
    for suite, groups, xlabel, fname in (
            ("complete-channels", list(CHANNEL_MASKS), "channel mask", "fig6_channels.png"),
            ("complete-joints", [joint_group(f) for f in JOINT_FRACTIONS], "masked joints (keypoints)", "fig6_joints.png")):
        rows = [(tag, res[tag][suite]) for tag in sorted(res) if suite in res[tag]]
        if not rows:
            continue
        fig, axes = plt.subplots(1, 2, figsize=(9, 3.4))
        x = np.arange(len(groups))
        for k, (tag, r) in enumerate(rows):
            succ = [r["groups"].get(g, {}).get("success", np.nan) for g in groups]
            err = [r["groups"].get(g, {}).get("mpjpe_mm", np.nan) for g in groups]
            label = controller_label(tag, res[tag])
            if suite == "complete-channels":
                w = 0.8 / len(rows)
                axes[0].bar(x + (k - (len(rows) - 1) / 2) * w, succ, w, label=label)
                axes[1].bar(x + (k - (len(rows) - 1) / 2) * w, err, w, label=label)
            else:
                axes[0].plot(x, succ, "o-", label=label)
                axes[1].plot(x, err, "o-", label=label)
        for ax, yl in zip(axes, ("success rate", "E_mpjpe (mm)")):
            ax.set_xticks(x, groups)
            ax.set_xlabel(xlabel)
            ax.set_ylabel(yl)
            ax.grid(alpha=0.3)
        axes[0].set_ylim(0, 1.02)
        axes[0].legend(fontsize=7)
        fig.suptitle(f"Figure 6 ({suite})", fontsize=10)
        fig.tight_layout()
        fig.savefig(d / fname, dpi=110)
        plt.close(fig)
        made.append(fname)
    return made


def _videos(res, d: Path, seconds: float, progress: bool) -> list[str]:
    from tqdm import tqdm

    from mhc_core.render import Marker, RenderConfig, render_video
    from mhc_core.sim.character import build_model

    model = build_model()
    cfg = RenderConfig(width=320, height=240)
    lines = ["Green discs: the reference body positions of the joints the directive selects.", "",
             "| Suite | Controller | Best | Worst |", "|---|---|---|---|"]
    todo = []
    for s in SUITES:
        # our policy's episodes; the baseline's only where there is no policy result
        tag = "" if s in res.get("", {}) else next((t for t in sorted(res) if s in res[t]), None)
        if tag is None:
            continue
        npz = d / f"{s}{tag}.episodes.npz"
        if npz.is_file():
            todo.append((s, tag, npz))
    for s, tag, npz in tqdm(todo, desc="videos", disable=not progress, leave=False):
        who = "OURS" if tag == "" else f"{tag[1:].upper()} BASELINE (no policy)"
        cells = []
        with np.load(npz) as z:
            for which in ("best", "worst"):
                row = json.loads(str(z[f"{which}_row"]))
                qpos, ref = z[f"{which}_qpos"], z[f"{which}_ref_pos"]
                joints = z[f"{which}_joints"]
                n = min(len(qpos), max(2, int(seconds * 30)))
                label = short_label(row["label"])
                text = f"{who}: {s}, {which}\n{label[:52]}\nMPJPE {row['mpjpe_mm']:.0f} mm, failed {row['failed_fraction']:.0%}"
                out = d / "videos" / f"{s}{tag}_{which}.mp4"

                def caption(t, text=text):
                    return f"{text}, t={t / 30:.1f}s"

                def markers(t, ref=ref, joints=joints):
                    return [Marker(ref[t, j], (0.1, 0.9, 0.2, 0.9), 0.035) for j in joints]

                render_video(model, qpos[:n], out, cfg, caption=caption, markers=markers, progress=False)
                cells.append(f"[{which}](videos/{out.name}): {_md(label)}, {row['mpjpe_mm']:.0f} mm")
        lines.append(f"| {SUITE_TITLES[s]} | {who.lower()} | {cells[0]} | {cells[1]} |")
    return lines


def _shown(d: Path) -> str:
    """The results folder as a reader of the committed report can find it: relative to the repository."""
    from mhc_core.paths import repo_relative

    return repo_relative(d) or str(d)


def write_report(d: str | Path, videos: bool = True, video_seconds: float = 4.0, progress: bool = True) -> Path:
    d = Path(d)
    res = load_results(d)
    if not res:
        raise FileNotFoundError(f"no suite results in {d}")
    L = ["# MHC evaluation report", "",
         f"Generated {time.strftime('%Y-%m-%d %H:%M')} by `mhc eval report` from `{_shown(d)}`. Definitions: docs/evaluation.md. "
         "E_mpjpe is root-relative, over the joints the directive selects; success = fewer than 10% failed frames "
         "(25% for catch-up), a frame failing when its largest joint error exceeds 1 m. "
         "The paper's numbers come from Isaac Gym with its own training budget; ours from MuJoCo with ours. "
         "The PD baseline is a reference point (no policy), never a result of ours.", ""]
    for tag, rs in sorted(res.items()):
        seen = {(r["controller"]["name"], r["controller"].get("samples")) for r in rs.values()}
        if len(seen) > 1:
            L += [f"**Warning:** the {controller_label(tag, rs)} results come from {len(seen)} different checkpoints "
                  f"or training stages: " + ", ".join(f"{s}: {rs[s]['controller']['name']} "
                                                     f"({rs[s]['controller'].get('samples', '?')} samples)" for s in rs), ""]
    L += ["## Table 1", ""] + table1(res)
    L += ["", "## Every suite, with the guards against standing still (global, root velocity) and shaking (jitter)", ""]
    L += _all_suites(res)
    L += ["", "## Figure 6: completing missing information", ""]
    figs = _figure6(res, d)
    L += [f"![{f}]({f})" for f in figs] + [""]
    L += _group_table(res, "complete-channels", list(CHANNEL_MASKS), "Channel mask") + [""]
    L += _group_table(res, "complete-joints", [joint_group(f) for f in JOINT_FRACTIONS], "Masked joints") + [""]
    L += ["## Imitation by whether a physical body can follow the clip", "",
          "A clip whose centre of mass drops faster than free fall (`python bench/clip_feasibility.py`) is one no "
          "simulated humanoid follows exactly, whatever its controller: it passes only by anticipating the drop.", ""]
    L += _feasibility_table(res) + [""]
    L += ["## Sub-groups of catch-up and held-out", ""]
    L += _group_table(res, "catchup", ["pose", "fallen"], "Start") + [""]
    L += _group_table(res, "heldout", ["single", "paired"], "Held-out case") + [""]
    if videos:
        L += ["## Videos: best and worst episode per suite (320x240, first seconds)", ""]
        L += _videos(res, d, video_seconds, progress) + [""]
    total = {tag: sum(r["wall_s"] for r in rs.values()) for tag, rs in res.items()}
    L += ["## Time", ""] + [f"- {controller_label(t, res[t])}: " + ", ".join(
        f"{s} {res[t][s]['wall_s']:.0f} s" for s in SUITES if s in res[t]) + f"; total {total[t]:.0f} s "
        f"on {next(iter(res[t].values()))['machine']['cpus']} CPUs" for t in sorted(res)]
    out = d / "REPORT.md"
    out.write_text("\n".join(L) + "\n")
    return out
