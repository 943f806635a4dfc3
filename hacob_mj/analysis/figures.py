"""The paper's figures from trial summaries (matplotlib, Agg; each saved as PNG and PDF).

fig3: interests of every module over one trial and that trial's final ball positions;
fig4: a typical trial's behaviour curves per condition (the trial closest to the
condition's mean) and the mean over trials with a 95 % confidence band; fig5: box plots
of the exploration measures with significance brackets; fig6: the tool-choice map of two
conditions side by side (blue: first tool, the long stick; red: second, the short one);
exploration_curves: exploration as a function of iterations (median over trials).
"""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .behaviour import CATEGORIES  # noqa: E402

COLOURS = {"hand": "#2ca02c", "stick": "#1f77b4", "object": "#d62728"}
TOOL_COLOURS = ("#1f4fd6", "#d62728")    # blue: stick 1 (first option), red: stick 2
MEASURE_TITLES = {"hand": "Hand", "stick_1": "Stick 1", "stick_2": "Stick 2", "object": "Object", "box": "Boxes"}
# pairs bracketed in Fig. 5 when both are present (the comparisons the paper discusses)
BRACKETS = (("F-RmB", "F-RGB"), ("F-RGB", "H-RMB"), ("H-RMB", "H-P-AMB"), ("H-P-AMB", "H-GR-AMB"),
            ("H-P-AMB", "H-P-AMB-CTC"))
FIG3_PREFERENCE = ("H-P-AMB", "H-P-AMB-CTC", "H-RMB", "H-GR-AMB")
FIG6_PREFERENCE = ("H-P-AMB", "H-P-AMB-CTC")


def _save(fig, out: Path, name: str) -> list[str]:
    files = []
    for ext in ("png", "pdf"):
        path = out / f"{name}.{ext}"
        fig.savefig(path, dpi=150 if ext == "png" else None, bbox_inches="tight")
        files.append(path.name)
    plt.close(fig)
    return files


def _by_condition(summaries, order):
    groups = {c: [] for c in order}
    for s in summaries:
        groups[s.condition].append(s)
    return groups


def _detail_trial(groups, preference, need):
    for cond in list(preference) + list(groups):
        for s in groups.get(cond, []):
            if s.detail and need(s.detail):
                return s
    return None


def fig3(trial, out: Path) -> list[str]:
    d = trial.detail
    inter = d["interests"]
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2), gridspec_kw={"width_ratios": [1.4, 1]})
    for j, name in enumerate(inter["names"]):
        ax1.plot(inter["iteration"], inter["interests"][:, j], lw=1.2, label=name)
    ax1.set_xlabel("iterations")
    ax1.set_ylabel("interest")
    ax1.set_title("Interest of each module")
    ax1.legend(fontsize=8, frameon=False)
    ax1.set_xlim(0, trial.n)
    obj, moved = d["object"], d["object_moved"]
    still = np.unique(obj[~moved], axis=0)      # thousands of copies of the rest position
    ax2.scatter(still[:, 0], still[:, 1], s=6, c="0.5", lw=0, label="ball not moved")
    ax2.scatter(obj[moved, 0], obj[moved, 1], s=2, c="#d4a017", lw=0, alpha=0.6, rasterized=True,
                label=f"ball moved ({int(moved.sum())} iterations)")
    xmin, xmax, ymin, ymax = d["bounds"]
    ax2.set_xlim(xmin, xmax)
    ax2.set_ylim(ymin, ymax)
    ax2.set_aspect("equal")
    ax2.set_xlabel("x")
    ax2.set_ylabel("y")
    ax2.set_title("Final ball positions")
    ax2.legend(fontsize=8, loc="lower left", frameon=False)
    fig.suptitle(f"{trial.condition}, seed {trial.seed} (of its condition, the trial that moved the ball most)", fontsize=10)
    return _save(fig, out, "fig3_interests")


def _typical(trials):
    stack = np.stack([t.pct for t in trials])
    mean = stack.mean(axis=0)
    return trials[int(np.argmin(((stack - mean) ** 2).sum(axis=(1, 2))))]


def fig4(groups, out: Path) -> list[str]:
    names = list(groups)
    fig, axes = plt.subplots(2, len(names), figsize=(3.2 * len(names), 5.6), squeeze=False, sharey=True)
    for j, cond in enumerate(names):
        trials = groups[cond]
        typ = _typical(trials)
        ax = axes[0, j]
        for k, cat in enumerate(CATEGORIES):
            ax.plot(typ.centres, typ.pct[k], color=COLOURS[cat], lw=0.8, label=cat)
        ax.set_title(f"{cond}\ntypical trial (seed {typ.seed})", fontsize=9)
        ax = axes[1, j]
        stack = np.stack([t.pct for t in trials])
        mean = stack.mean(axis=0)
        for k, cat in enumerate(CATEGORIES):
            ax.plot(typ.centres, mean[k], color=COLOURS[cat], lw=1.0, label=cat)
            if len(trials) > 1:
                half = 1.96 * stack[:, k].std(axis=0, ddof=1) / np.sqrt(len(trials))
                ax.fill_between(typ.centres, mean[k] - half, mean[k] + half, color=COLOURS[cat],
                                alpha=0.25, lw=0)
        ax.set_title(f"mean of {len(trials)} trials, 95 % CI" if len(trials) > 1 else "1 trial (no band)",
                     fontsize=9)
        ax.set_xlabel("iterations")
        for row in (0, 1):
            axes[row, j].set_ylim(-2, 102)
            axes[row, j].set_xlim(0, typ.centres[-1] + 50)
    axes[0, 0].set_ylabel("% of iterations (bins of 100)")
    axes[1, 0].set_ylabel("% of iterations (bins of 100)")
    axes[0, 0].legend(fontsize=8, frameon=False)
    fig.tight_layout()
    return _save(fig, out, "fig4_behaviours")


def _bracket_pairs(names):
    pairs = [p for p in BRACKETS if p[0] in names and p[1] in names]
    if not pairs:
        pairs = list(zip(names[:-1], names[1:]))
    return pairs


def fig5(groups, tests, out: Path) -> list[str]:
    names = list(groups)
    measures = list(next(iter(groups.values()))[0].exploration)
    lookup = {(t["measure"], t["a"], t["b"]): t for t in tests}
    lookup.update({(t["measure"], t["b"], t["a"]): t for t in tests})
    fig, axes = plt.subplots(1, len(measures), figsize=(2.9 * len(measures), 4.4), squeeze=False)
    for ax, m in zip(axes[0], measures):
        data = [[t.exploration[m] for t in groups[c]] for c in names]
        ax.boxplot(data, widths=0.6, medianprops={"color": "#d62728"}, flierprops={"markersize": 3})
        ax.set_xticks(range(1, len(names) + 1), names, rotation=60, ha="right", fontsize=8)
        ax.set_title(MEASURE_TITLES.get(m, m))
        top = max(max(d) for d in data)
        bottom = min(min(d) for d in data)
        span = (top - bottom) or max(1.0, abs(top))
        level = top + 0.06 * span
        for a, b in _bracket_pairs(names):
            t = lookup.get((m, a, b))
            if not t or not t["stars"]:
                continue
            xa, xb = names.index(a) + 1, names.index(b) + 1
            ax.plot([xa, xa, xb, xb], [level, level + 0.02 * span, level + 0.02 * span, level], c="k", lw=0.8)
            ax.text((xa + xb) / 2, level + 0.025 * span, t["stars"], ha="center", va="bottom", fontsize=8)
            level += 0.1 * span
        ax.set_ylim(min(0, bottom), level + 0.05 * span)
    axes[0, 0].set_ylabel("cells reached (boxes: boxes reached)")
    fig.suptitle("Exploration of the sensory spaces (Mann-Whitney U: * p<0.05 .. **** p<0.0001)", fontsize=10)
    fig.tight_layout()
    return _save(fig, out, "fig5_exploration")


def fig6(trials, out: Path) -> list[str]:
    fig, axes = plt.subplots(1, len(trials), figsize=(4.6 * len(trials), 4.6), squeeze=False)
    for ax, trial in zip(axes[0], trials):
        tools = trial.detail["tools"]
        goal, tool = tools["goal"], tools["tool"]
        for k in range(len(tools["options"])):
            sel = tool == k
            label = f"module {tools['options'][k]} ({'stick 1' if k == 0 else 'stick 2' if k == 1 else 'tool'})"
            ax.scatter(goal[sel, 0], goal[sel, 1], s=3, lw=0, c=TOOL_COLOURS[k % 2], alpha=0.7, rasterized=True,
                       label=f"{label}: {int(sel.sum())}")
        xmin, xmax, ymin, ymax = trial.detail["bounds"]
        ax.set_xlim(xmin, xmax)
        ax.set_ylim(ymin, ymax)
        ax.set_aspect("equal")
        ax.set_xlabel("object goal x")
        ax.set_ylabel("object goal y")
        ax.set_title(f"{trial.condition}, seed {trial.seed}")
        ax.legend(fontsize=8, loc="lower left", frameon=False, markerscale=3)
    fig.suptitle("Chosen tool depending on the object goal position", fontsize=10)
    fig.tight_layout()
    return _save(fig, out, "fig6_tool_choice")


def exploration_curves(groups, out: Path) -> list[str]:
    measures = list(next(iter(groups.values()))[0].exploration)
    fig, axes = plt.subplots(1, len(measures), figsize=(2.9 * len(measures), 3.4), squeeze=False)
    for ax, m in zip(axes[0], measures):
        for cond, trials in groups.items():
            ax.plot(trials[0].exploration_at, np.median([t.exploration_curve[m] for t in trials], axis=0),
                    lw=1.0, label=cond)
        ax.set_title(MEASURE_TITLES.get(m, m))
        ax.set_xlabel("iterations")
    axes[0, 0].set_ylabel("reached (median over trials)")
    axes[0, -1].legend(fontsize=7, frameon=False)
    fig.tight_layout()
    return _save(fig, out, "exploration_curves")


def make_all(summaries, report: dict, out: Path) -> tuple[dict[str, list[str]], list[str]]:
    """Draw every figure the trials allow; say in notes why any is missing."""
    groups = _by_condition(summaries, list(report["conditions"]))
    made, notes = {}, []
    t3 = _detail_trial(groups, FIG3_PREFERENCE, lambda d: d["interests"]["interests"].shape[1] > 1)
    if t3 is not None:
        made["fig3"] = fig3(t3, out)
    else:
        notes.append("Fig. 3 not drawn: no hierarchical trial (interests of several modules).")
    made["fig4"] = fig4(groups, out)
    made["fig5"] = fig5(groups, report["tests"], out)
    six = []
    for cond in list(FIG6_PREFERENCE) + list(groups):
        t = _detail_trial({cond: groups.get(cond, [])}, (), lambda d: d["tools"]["choice"].size > 0)
        if t is not None and t not in six:
            six.append(t)
        if len(six) == 2:
            break
    if six:
        made["fig6"] = fig6(six, out)
        if len(six) < 2:
            notes.append("Fig. 6 shows one condition: only one condition has tool choices.")
    else:
        notes.append("Fig. 6 not drawn: no trial made a tool choice.")
    made["exploration_curves"] = exploration_curves(groups, out)
    return made, notes
