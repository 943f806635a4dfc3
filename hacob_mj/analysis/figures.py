"""The paper's figures from trial summaries (matplotlib, Agg; each saved as PNG and PDF).

fig3: a typical trial's module interests and its final ball positions (binned on the
exploration grid); fig4: a typical trial's behaviour curves per condition and the mean over
trials with a 95 % confidence band, the authors' exact mean curves dashed where the
package has them, the paper's late percentages elsewhere; fig5: exploration box plots with
the paper's medians marked and Mann-Whitney brackets (ours, and the paper's stars where
transcribed); fig6: the tool-choice map of two conditions' typical trials (blue: the long
stick, red: the short one; binned); exploration_curves: exploration as a function of
iterations (median over trials); headline: Table 1 and object exploration, ours against
the paper. A typical trial is the one whose behaviour curves are closest to its
condition's mean.
"""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402
from matplotlib.ticker import FuncFormatter  # noqa: E402

from ..reference.authors import load_reference  # noqa: E402
from . import published  # noqa: E402
from .behaviour import CATEGORIES  # noqa: E402

COLOURS = {"hand": "#2ca02c", "stick": "#1f77b4", "object": "#d62728"}
TOOL_COLOURS = ("#1f4fd6", "#d62728")    # blue: stick 1 (first option), red: stick 2
MEASURE_TITLES = {"hand": "Hand", "stick_1": "Stick 1", "stick_2": "Stick 2", "object": "Object",
                  "box": "Boxes (none excluded)", "box_authors": "Boxes (authors' count:\n'none' counts as one)"}
FIG5_MEASURES = ("hand", "stick_1", "stick_2", "object", "box_authors")   # the paper's five panels
# pairs bracketed in Fig. 5 when both are present (the comparisons the paper discusses)
BRACKETS = (("F-RmB", "F-RGB"), ("F-RGB", "H-RMB"), ("H-RMB", "H-P-AMB"), ("H-P-AMB", "H-GR-AMB"),
            ("H-P-AMB", "H-P-AMB-CTC"))
FIG3_PREFERENCE = ("H-P-AMB", "H-P-AMB-CTC", "H-RMB", "H-GR-AMB")
FIG6_PREFERENCE = ("H-P-AMB", "H-P-AMB-CTC")
KILO = FuncFormatter(lambda x, _: f"{x / 1000:g}k" if x else "0")
LATE_START = published.PAPER_ITERATIONS * (1 - 0.2)   # the paper's last 20 % (its late values)


# every figure a report may draw (report.REPORT_FILES: what it may replace in its folder)
FIGURES = ("fig_headline", "fig3_interests", "fig4_behaviours", "fig5_exploration", "fig6_tool_choice",
           "exploration_curves", "sensitivity")
FIGURE_FILES = tuple(f"{name}.{ext}" for name in FIGURES for ext in ("png", "pdf"))


def save_figure(fig, out: Path, name: str) -> list[str]:
    files = []
    for ext in ("png", "pdf"):
        path = out / f"{name}.{ext}"
        # no creation date in the PDF: a report regenerated from the same trials has the same bytes
        fig.savefig(path, dpi=150 if ext == "png" else None, bbox_inches="tight",
                    metadata={"CreationDate": None} if ext == "pdf" else None)
        files.append(path.name)
    plt.close(fig)
    return files


def typical(trials):
    """The trial whose behaviour curves are closest (least squares) to the mean of its
    condition's; the lowest seed on ties (trials come sorted by seed)."""
    stack = np.stack([t.pct for t in trials])
    return trials[int(np.argmin(((stack - stack.mean(axis=0)) ** 2).sum(axis=(1, 2))))]


def _grid_image(cells: np.ndarray, values: np.ndarray, n: int) -> np.ndarray:
    """Values of flat cell indices (ix * n + iy) as an image indexed [iy, ix]."""
    img = np.zeros((n, n) + values.shape[1:], dtype=float)
    img[cells % n, cells // n] = values
    return img


def fig3(trial, out: Path) -> list[str]:
    s, spec = trial.summary, trial.meta["spec"]
    inter = s["interests"]
    x = (np.arange(inter.shape[0]) + 1) * spec["interests_every"]
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2), gridspec_kw={"width_ratios": [1.4, 1]})
    for j, name in enumerate(spec["module_names"]):
        ax1.plot(x, inter[:, j], lw=1.2, label=name)
    ax1.set_xlabel("iterations")
    ax1.set_ylabel("interest")
    ax1.set_title("Interest of each module")
    ax1.legend(fontsize=8, frameon=False)
    ax1.set_xlim(0, trial.n)
    n, (xmin, xmax, ymin, ymax) = spec["grid"]["cells"], spec["grid"]["bounds"]
    img = _grid_image(s["ball_cells"], s["ball_counts"], n)
    rest = np.unravel_index(np.argmax(img), img.shape)       # the ball at rest: most episodes
    moved = img.copy()
    moved[rest] = 0
    shown = np.ma.masked_equal(moved, 0)
    if shown.count():
        im = ax2.imshow(shown, origin="lower", extent=(xmin, xmax, ymin, ymax), cmap="YlOrBr",
                        norm=LogNorm(vmin=1, vmax=max(2, moved.max())), interpolation="nearest")
        fig.colorbar(im, ax=ax2, fraction=0.046, pad=0.04, label="episodes ending in the cell")
    cx = xmin + (rest[1] + 0.5) * (xmax - xmin) / n
    cy = ymin + (rest[0] + 0.5) * (ymax - ymin) / n
    ax2.plot([cx], [cy], "s", mfc="none", mec="0.4", ms=6, label="ball at rest")
    ax2.set_xlim(xmin, xmax)
    ax2.set_ylim(ymin, ymax)
    ax2.set_aspect("equal")
    ax2.set_xlabel("x")
    ax2.set_ylabel("y")
    ax2.set_title(f"Final ball positions ({int(moved.sum())} moved)")
    ax2.legend(fontsize=8, loc="lower left", frameon=False)
    fig.suptitle(f"{trial.condition}, seed {trial.seed} (its condition's typical trial)", fontsize=10)
    return save_figure(fig, out, "fig3_interests")


def _reference_overlay(ax, cond: str, k: int, cat: str, reference: dict, late: dict, n: int) -> None:
    key = f"{cond}/{cat}"
    if key in reference:
        keep = reference["iterations"] < n
        # their point 100 k is the bin of rows [100 k, 100 k + 100): our bin centre + 50
        ax.plot(reference["iterations"][keep] + 50, reference[key][keep], color="k", ls="--", lw=0.8,
                label="authors' mean (100 trials)" if k == 0 else None)
    elif cond in late and n > LATE_START:    # where the paper's late window lies (not on shorter trials)
        ax.hlines(late[cond]["pct"][cat], LATE_START, n, colors=COLOURS[cat], linestyles=":", lw=2.5,
                  label="paper, iterations 80k-100k" if k == 0 else None)


def fig4(groups, out: Path) -> list[str]:
    names = list(groups)
    reference = load_reference()
    late = published.late_values(reference)
    fig, axes = plt.subplots(2, len(names), figsize=(3.2 * len(names), 5.6), squeeze=False, sharey=True)
    for j, cond in enumerate(names):
        trials = groups[cond]
        typ = typical(trials)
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
            _reference_overlay(ax, trials[0].base_condition, k, cat, reference, late, typ.n)
        ax.set_title(f"mean of {len(trials)} trials, 95 % CI" if len(trials) > 1 else "1 trial (no band)",
                     fontsize=9)
        ax.set_xlabel("iterations")
        for row in (0, 1):
            axes[row, j].set_ylim(-2, 102)
            axes[row, j].set_xlim(0, typ.centres[-1] + 50)
            axes[row, j].xaxis.set_major_formatter(KILO)
    axes[0, 0].set_ylabel("% of iterations (bins of 100)")
    axes[1, 0].set_ylabel("% of iterations (bins of 100)")
    labels = {}
    for ax in axes[1]:
        for handle, label in zip(*ax.get_legend_handles_labels()):
            labels.setdefault(label, handle)
    fig.tight_layout(rect=(0, 0.06, 1, 1))
    fig.legend(labels.values(), labels.keys(), loc="lower center", ncol=len(labels), fontsize=8, frameon=False)
    return save_figure(fig, out, "fig4_behaviours")


def fig5_pairs(names) -> list[tuple[str, str]]:
    """The pairs Fig. 5 brackets: the paper's where present, else neighbours."""
    pairs = [p for p in BRACKETS if p[0] in names and p[1] in names]
    return pairs or list(zip(names[:-1], names[1:]))


def fig5(groups, tests, out: Path) -> list[str]:
    names = list(groups)
    have = next(iter(groups.values()))[0].exploration
    measures = [m for m in FIG5_MEASURES if m in have] or list(have)
    lookup = {(t["measure"], t["a"], t["b"]): t for t in tests}
    lookup.update({(t["measure"], t["b"], t["a"]): t for t in tests})
    paper_stars = {}
    for (m, a, b), s in published.FIG5_STARS.items():
        paper_stars[(m, a, b)] = paper_stars[(m, b, a)] = s
    fig, axes = plt.subplots(1, len(measures), figsize=(2.9 * len(measures), 4.6), squeeze=False)
    conditions = {c: groups[c][0].base_condition for c in names}
    for ax, m in zip(axes[0], measures):
        data = [[t.exploration[m] for t in groups[c]] for c in names]
        ax.boxplot(data, positions=[i + 0.82 for i in range(len(names))], widths=0.32,
                   medianprops={"color": "#d62728"}, flierprops={"markersize": 3}, manage_ticks=False)
        # the authors' box beside ours, from their exact median and quartiles (no whiskers:
        # the figure's values give none)
        theirs = published.FIG5.get(m, {})
        stats = [(i + 1.18, theirs[conditions[c]]) for i, c in enumerate(names) if conditions[c] in theirs]
        if stats:
            ax.bxp([{"med": q["median"], "q1": q["q1"], "q3": q["q3"], "whislo": q["q1"], "whishi": q["q3"],
                     "fliers": []} for _, q in stats], positions=[x for x, _ in stats], widths=0.32,
                   showcaps=False, patch_artist=True, manage_ticks=False,
                   boxprops={"facecolor": "#d9d9d9", "edgecolor": "#555555"},
                   medianprops={"color": "black"})
            ax.plot([], [], "s", color="#d9d9d9", mec="#555555", label="authors (100 trials)")
            ax.plot([], [], "s", color="white", mec="black", label="ours")
            ax.legend(fontsize=7, frameon=False, loc="best", numpoints=1)
        ax.set_xticks(range(1, len(names) + 1), names, rotation=60, ha="right", fontsize=8)
        ax.set_xlim(0.4, len(names) + 0.6)
        ax.set_title(MEASURE_TITLES.get(m, m), fontsize=9)
        values = [v for d in data for v in d] + [q[k] for _, q in stats for k in ("q1", "q3")]
        top, bottom = max(values), min(values)
        span = (top - bottom) or max(1.0, abs(top))
        level = top + 0.06 * span
        for a, b in fig5_pairs(names):
            t = lookup.get((m, a, b))
            their_stars = paper_stars.get((m, a, b))
            if not (t and t["stars"]) and not their_stars:
                continue
            xa, xb = names.index(a) + 1, names.index(b) + 1
            label = (t["stars"] if t else "") or "ns"
            if their_stars is not None:
                label += f" (paper {their_stars or 'ns'})"
            ax.plot([xa, xa, xb, xb], [level, level + 0.02 * span, level + 0.02 * span, level], c="k", lw=0.8)
            ax.text((xa + xb) / 2, level + 0.025 * span, label, ha="center", va="bottom", fontsize=7)
            level += 0.1 * span
        ax.set_ylim(min(0, bottom), level + 0.05 * span)
    axes[0, 0].set_ylabel("cells reached (boxes: boxes reached)")
    fig.suptitle("Exploration of the sensory spaces: ours (left of each pair) and the authors' (grey: median and "
                 "quartiles); Mann-Whitney U of ours (* p<0.05 .. **** p<0.0001)", fontsize=10)
    fig.tight_layout()
    return save_figure(fig, out, "fig5_exploration")


def _tool_image(trial) -> np.ndarray:
    """RGBA image of the binned tool-choice map: the colour of the cell's share of each
    tool (blue to red), opacity rising with the number of choices."""
    s, spec = trial.summary, trial.meta["spec"]
    n = spec["grid"]["cells"]
    counts = s["tool_counts"].astype(float)
    total = counts.sum(axis=1)
    second = counts[:, 1] / total if counts.shape[1] > 1 else np.zeros_like(total)
    rgb = np.outer(1 - second, matplotlib.colors.to_rgb(TOOL_COLOURS[0])) + \
        np.outer(second, matplotlib.colors.to_rgb(TOOL_COLOURS[1]))
    alpha = 0.35 + 0.65 * np.log1p(total) / np.log1p(max(total.max(), 1.0))
    return _grid_image(s["tool_cells"], np.column_stack([rgb, alpha]), n)


def fig6(trials, out: Path) -> list[str]:
    fig, axes = plt.subplots(1, len(trials), figsize=(4.6 * len(trials), 4.6), squeeze=False)
    for ax, trial in zip(axes[0], trials):
        spec = trial.meta["spec"]
        xmin, xmax, ymin, ymax = spec["grid"]["bounds"]
        ax.imshow(_tool_image(trial), origin="lower", extent=(xmin, xmax, ymin, ymax), interpolation="nearest")
        per_tool = trial.summary["tool_counts"].sum(axis=0)
        for k, option in enumerate(spec["tool_options"]):
            what = "stick 1" if k == 0 else "stick 2" if k == 1 else "tool"
            ax.plot([], [], "s", color=TOOL_COLOURS[k % 2], label=f"module {option} ({what}): {int(per_tool[k])}")
        ax.set_xlim(xmin, xmax)
        ax.set_ylim(ymin, ymax)
        ax.set_aspect("equal")
        ax.set_xlabel("object goal x")
        ax.set_ylabel("object goal y")
        ax.set_title(f"{trial.condition}, seed {trial.seed} (typical trial)")
        ax.legend(fontsize=8, loc="lower left", frameon=False)
    fig.suptitle("Chosen tool depending on the object goal position (cells of the exploration grid; "
                 "colour: share of each tool, opacity: number of choices)", fontsize=9)
    fig.tight_layout()
    return save_figure(fig, out, "fig6_tool_choice")


def exploration_curves(groups, out: Path) -> list[str]:
    measures = list(next(iter(groups.values()))[0].exploration)
    fig, axes = plt.subplots(1, len(measures), figsize=(2.9 * len(measures), 3.4), squeeze=False)
    for ax, m in zip(axes[0], measures):
        for cond, trials in groups.items():
            ax.plot(trials[0].exploration_at, np.median([t.exploration_curve[m] for t in trials], axis=0),
                    lw=1.0, label=cond)
        ax.set_title(MEASURE_TITLES.get(m, m), fontsize=9)
        ax.set_xlabel("iterations")
    axes[0, 0].set_ylabel("reached (median over trials)")
    axes[0, -1].legend(fontsize=7, frameon=False)
    fig.tight_layout()
    return save_figure(fig, out, "exploration_curves")


def headline(report: dict, out: Path) -> list[str]:
    """Table 1 (criteria met with 95 % intervals, median abrupt changes) and object
    exploration, ours beside the paper's, per condition."""
    conds = report["conditions"]
    names = list(conds)
    x = np.arange(len(names))
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.2))
    ours = [conds[c]["waves_valid_pct"] for c in names]
    lo = [conds[c]["waves_valid_ci"][0] for c in names]
    hi = [conds[c]["waves_valid_ci"][1] for c in names]
    ax = axes[0]
    ax.bar(x - 0.2, ours, 0.4, yerr=[np.subtract(ours, lo), np.subtract(hi, ours)], capsize=3, color="#1f77b4",
           label="ours (95 % Wilson interval)")
    pub = [published.TABLE1.get(c, {}).get("waves_valid") for c in names]
    ax.bar([xi + 0.2 for xi, p in zip(x, pub) if p is not None], [p for p in pub if p is not None], 0.4,
           color="0.6", label="paper (100 trials)")
    ax.set_ylabel("% of trials meeting the criteria")
    ax.set_title("Overlapping waves (Table 1)")
    ax.set_ylim(0, 100)
    ax = axes[1]
    for i, c in enumerate(names):
        a = conds[c]["abrupt_changes"]
        ax.errorbar([i - 0.1], [a["median"]], yerr=[[a["median"] - a["q1"]], [a["q3"] - a["median"]]], fmt="o",
                    color="#1f77b4", capsize=3, label="ours (median, quartiles)" if i == 0 else None)
        if c in published.TABLE1:
            ax.plot([i + 0.1], [published.TABLE1[c]["abrupt_changes_median"]], "D", color="0.4",
                    label="paper (median)" if i == 0 else None)
    ax.set_ylabel("abrupt changes per trial")
    ax.set_title("Abrupt changes (Table 1)")
    ax = axes[2]
    for i, c in enumerate(names):
        q = conds[c]["exploration"]["object"]
        ax.errorbar([i - 0.1], [q["median"]], yerr=[[q["median"] - q["q1"]], [q["q3"] - q["median"]]], fmt="o",
                    color="#d62728", capsize=3, label="ours (median, quartiles)" if i == 0 else None)
        p = published.FIG5_MEDIANS["object"].get(c)
        if p is not None:
            ax.plot([i + 0.1], [p], "D", color="0.4", label="paper (median, Fig. 5)")
    ax.set_ylabel("object cells reached")
    ax.set_title("Object exploration (Fig. 5)")
    for ax in axes:
        ax.set_xticks(x, names, rotation=45, ha="right", fontsize=8)
        handles, labels = ax.get_legend_handles_labels()
        keep = dict(zip(labels, handles))
        ax.legend(keep.values(), keep.keys(), fontsize=7, frameon=False, loc="upper left")
    fig.suptitle(f"{report['world']}: {sum(c['trials'] for c in conds.values())} trials of {report['iterations']} "
                 "iterations, beside the paper", fontsize=10)
    fig.tight_layout()
    return save_figure(fig, out, "fig_headline")


def _by_condition(summaries, order):
    groups = {c: [] for c in order}
    for s in summaries:
        groups[s.condition].append(s)
    return groups


def make_all(summaries, report: dict, out: Path) -> tuple[dict[str, list[str]], list[str]]:
    """Draw every figure the trials allow; say in notes why any is missing."""
    groups = _by_condition(summaries, list(report["conditions"]))
    made, notes = {"headline": headline(report, out)}, []
    hier = [c for c in list(FIG3_PREFERENCE) + list(groups)
            if groups.get(c) and groups[c][0].summary["interests"].shape[1] > 1]
    if hier:
        made["fig3"] = fig3(typical(groups[hier[0]]), out)
    else:
        notes.append("Fig. 3 not drawn: no hierarchical trial (interests of several modules).")
    made["fig4"] = fig4(groups, out)
    made["fig5"] = fig5(groups, report["tests"], out)
    chose = [c for c in dict.fromkeys(list(FIG6_PREFERENCE) + list(groups))
             if groups.get(c) and typical(groups[c]).summary["tool_counts"].sum() > 0][:2]
    if chose:
        made["fig6"] = fig6([typical(groups[c]) for c in chose], out)
        if len(chose) < 2:
            notes.append("Fig. 6 shows one condition: only one condition's typical trial made tool choices.")
    else:
        notes.append("Fig. 6 not drawn: no typical trial made a tool choice.")
    made["exploration_curves"] = exploration_curves(groups, out)
    return made, notes
