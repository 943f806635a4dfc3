"""Our trials beside the authors' own (``hacob-mj fidelity RUN_DIR``).

The package carries a compact copy of the authors' data (``hacob_mj/reference/authors.npz``,
built by scripts/make_reference.py from shared/reference): the exact mean behaviour curves
of their 100 F-RmB, F-RGB and H-P-AMB trials, and the mean and quartiles of every module's
interest over their 100 H-P-AMB and 100 H-RMB trials. For each condition (suite label)
under a run directory this puts our mean curves and interests beside theirs: windowed
means in a table (``fidelity.md``, ``fidelity.json``) and two figures.

Behaviour: iterations are counted as the authors counted them, bootstrap included: our
trial row t is their iteration t, and the behaviour bin of rows [100 k, 100 k + 100) is
their point 100 k. Interests: the authors' curves leave the bootstrap out. Their first
point is already the level our learner reaches about 100 learning iterations after the
bootstrap (every interest is exactly 0 until then), so their point 100 k is compared with
our interest at the end of learning iteration 100 (k + 1), row bootstrap + 100 k + 99.
A window [a, b) holds the bins (points) whose index lies in it.
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..fileio import check_folder, check_replaceable, read_json_dict, write_atomic, write_json_atomic
from ..reference.authors import load_reference
from .behaviour import BIN, CATEGORIES
from ..run_folder import TRIAL_GLOB, find_inputs
from .trial_measures import by_configuration, load_summaries

BEHAVIOUR_WINDOWS = ((1000, 3000), (3000, 5000), (5000, 10000), (30000, 50000), (80000, 100000))
INTEREST_WINDOWS = ((5000, 10000), (15000, 20000), (40000, 50000), (80000, 100000))
INTEREST_EVERY = 100       # the authors' interest curves have a point every 100 iterations
# the fidelity targets (docs/authors-data.md): 'stick' within 3 points; 'object' within 2 points, or within a factor
# 1.5 where the authors' exceed 4 %; each module's mean interest within 25 %
STICK_POINTS, OBJECT_POINTS, OBJECT_FACTOR, OBJECT_FACTOR_ABOVE = 3.0, 2.0, 1.5, 4.0
INTEREST_RELATIVE = 0.25
FIDELITY_FILES = ("fidelity.md", "fidelity.json", "fidelity_curves.png", "fidelity_interests.png")


def reference_conditions(ref: dict, what: str) -> set[str]:
    if what == "curves":
        return {k.split("/")[0] for k in ref if k.endswith("/hand") and not k.startswith("interests/")}
    return {k.split("/")[1] for k in ref if k.startswith("interests/") and k.endswith("/mean")}


@dataclass
class LabelTrials:
    """The trials of one suite label, reduced to curves sampled as the authors' are."""

    label: str
    condition: str
    env: str
    n: int                                        # episodes per trial (bootstrap included)
    seeds: list[int] = field(default_factory=list)
    pct: list[np.ndarray] = field(default_factory=list)          # (3, bins) each
    interests: list[np.ndarray] = field(default_factory=list)    # (modules, points) each
    modules: list[int] = field(default_factory=list)


def collect(run_dir: str | os.PathLike) -> dict[str, LabelTrials]:
    """Every trial under ``run_dir`` (trial files or their summaries, read as the report
    reads them: ``trial_measures.load_summaries``), grouped by configuration and named as the
    report names its rows (``trial_measures.by_configuration``: ``H-P-AMB+nn_tie_rule=random``);
    trials of one configuration must share a world and a length (an error names the odd
    one)."""
    files = find_inputs(run_dir)
    if not files:
        raise ValueError(f"no {TRIAL_GLOB} files or summaries under {run_dir}")
    out: dict[str, LabelTrials] = {}
    for s in by_configuration(load_summaries(files)[0])[0]:
        meta = s.meta["trial"]
        if s.bootstrap % INTEREST_EVERY:
            raise ValueError(f"{s.path}: a bootstrap of {s.bootstrap} episodes is not a multiple of "
                             f"{INTEREST_EVERY}; the authors' interest points cannot be aligned")
        group = out.setdefault(s.condition, LabelTrials(s.condition, s.base_condition, s.env, s.n,
                                                        modules=[int(x) for x in meta.get("modules", [])]))
        if (group.env, group.n) != (s.env, s.n):
            raise ValueError(f"{s.path}: {s.env}, {s.n} episodes; the other {s.condition!r} trials are "
                             f"{group.env}, {group.n} episodes")
        group.seeds.append(s.seed)
        group.pct.append(s.pct)
        # the summary's interest b is after episode 100 b + 100: point k of the authors'
        # (after learning iteration 100 (k + 1)) is b = bootstrap / 100 + k
        group.interests.append(np.asarray(s.summary["interests"], dtype=float).T[:, s.bootstrap // INTEREST_EVERY:])
    return out


def _window(index: np.ndarray, a: int, b: int) -> np.ndarray:
    return (index >= a) & (index < b)


def _mean_sem(x: np.ndarray) -> tuple[float, float]:
    x = np.asarray(x, dtype=float)
    sem = float(x.std(ddof=1) / np.sqrt(len(x))) if len(x) > 1 else float("nan")
    return float(x.mean()), sem


def behaviour_rows(group: LabelTrials, ref: dict) -> list[dict]:
    """Per window: our mean (and its standard error over trials) and the authors' mean
    of each behaviour, and whether the issue's targets are met."""
    pct = np.stack(group.pct)                       # (trials, 3, bins)
    ours_index = np.arange(pct.shape[2]) * BIN
    theirs_index = ref["iterations"]
    rows = []
    for a, b in BEHAVIOUR_WINDOWS:
        w = _window(ours_index, a, b)
        if not w.any() or (ours_index[w][-1] + BIN < min(b, group.n)):
            continue
        row = {"window": [a, b], "ours": {}, "sem": {}, "authors": {}}
        for c, name in enumerate(CATEGORIES):
            row["ours"][name], row["sem"][name] = _mean_sem(pct[:, c, w].mean(axis=1))
            key = f"{group.condition}/{name}"
            wt = _window(theirs_index, a, b)
            if key in ref and wt.any():
                row["authors"][name] = float(np.mean(ref[key][wt]))
        if row["authors"]:
            ds = abs(row["ours"]["stick"] - row["authors"]["stick"])
            ours_o, theirs_o = row["ours"]["object"], row["authors"]["object"]
            ok_o = abs(ours_o - theirs_o) <= OBJECT_POINTS or (
                theirs_o > OBJECT_FACTOR_ABOVE and 1 / OBJECT_FACTOR <= ours_o / theirs_o <= OBJECT_FACTOR)
            row["target_met"] = {"stick": bool(ds <= STICK_POINTS), "object": bool(ok_o)}
        rows.append(row)
    return rows


def interest_rows(group: LabelTrials, ref: dict) -> list[dict]:
    """Per window: each module's mean interest, ours against the authors' (their mean over
    trials), and whether it is within 25 % of theirs."""
    key = f"interests/{group.condition}/mean"
    if key not in ref or not group.interests:
        return []
    ours = np.stack(group.interests)                # (trials, modules, points)
    ours_index = np.arange(ours.shape[2]) * INTEREST_EVERY
    theirs, theirs_index = ref[key], ref["interests/iterations"]
    rows = []
    for a, b in INTEREST_WINDOWS:
        w, wt = _window(ours_index, a, b), _window(theirs_index, a, b)
        if not w.any() or ours_index[w][-1] + INTEREST_EVERY < min(b, group.n):
            continue
        mine = ours[:, :, w].mean(axis=2)                    # (trials, modules)
        their = np.nanmean(theirs[:, wt], axis=1)
        ratio = mine.mean(axis=0) / their
        rows.append({"window": [a, b], "modules": group.modules,
                     "ours": [float(x) for x in mine.mean(axis=0)],
                     "sem": [float(x) for x in mine.std(axis=0, ddof=1) / np.sqrt(len(mine))]
                     if len(mine) > 1 else [float("nan")] * mine.shape[1],
                     "authors": [float(x) for x in their],
                     "ratio": [float(x) for x in ratio],
                     "target_met": [bool(abs(r - 1) <= INTEREST_RELATIVE) for r in ratio]})
    return rows


def compare(groups: dict[str, LabelTrials], ref: dict) -> dict:
    out = {}
    for label, g in groups.items():
        out[label] = {"condition": g.condition, "env": g.env, "trials": len(g.pct),
                      "episodes": g.n, "seeds": sorted(g.seeds),
                      "behaviour": behaviour_rows(g, ref), "interests": interest_rows(g, ref)}
    return out


def _fmt_window(w) -> str:
    a, b = w
    return f"{a // 1000}k-{b // 1000}k"


def markdown(result: dict) -> str:
    lines = ["# Our trials beside the authors'", "",
             "Windows count iterations as the authors did (bootstrap included). Ours: mean over "
             "trials ± standard error; authors: mean of their 100 trials (exact curves). "
             f"Targets: 'stick' within {STICK_POINTS:g} points, 'object' within {OBJECT_POINTS:g} "
             f"points or a factor {OBJECT_FACTOR:g} above {OBJECT_FACTOR_ABOVE:g} %, module interests "
             f"within {INTEREST_RELATIVE:.0%}.", "",
             "## Behaviour (% of iterations)", "",
             "| label | trials | window | hand ours / authors | stick ours / authors | object ours / authors | targets |",
             "| --- | ---: | --- | --- | --- | --- | --- |"]
    for label, r in result.items():
        for row in r["behaviour"]:
            cells = []
            for name in CATEGORIES:
                theirs = row["authors"].get(name)
                cells.append(f"{row['ours'][name]:.2f} ± {row['sem'][name]:.2f} / "
                             + (f"{theirs:.2f}" if theirs is not None else "-"))
            met = row.get("target_met")
            mark = "-" if met is None else ", ".join(f"{k} {'ok' if v else 'MISSED'}" for k, v in met.items())
            lines.append(f"| {label} | {r['trials']} | {_fmt_window(row['window'])} | " + " | ".join(cells)
                         + f" | {mark} |")
    if any(r["interests"] for r in result.values()):
        lines += ["", "## Module interests (mean over the window)", "",
                  "| label | trials | window | " + " | ".join(f"module {m} ours / authors" for m in range(1, 7)) + " |",
                  "| --- | ---: | --- | " + " | ".join("---" for _ in range(6)) + " |"]
        for label, r in result.items():
            for row in r["interests"]:
                cells = [f"{o:.3f} / {a:.3f}{'' if ok else ' ✗'}"
                         for o, a, ok in zip(row["ours"], row["authors"], row["target_met"])]
                lines.append(f"| {label} | {r['trials']} | {_fmt_window(row['window'])} | " + " | ".join(cells) + " |")
        lines += ["", f"✗: more than {INTEREST_RELATIVE:.0%} away from the authors' mean."]
    bare = [label for label, r in result.items()
            if not r["interests"] and not any(row["authors"] for row in r["behaviour"])]
    if bare:
        lines += ["", "Nothing of the authors' to compare with (they did not publish the condition, or the "
                  f"trials are shorter than its windows): {', '.join(bare)}."]
    return "\n".join(lines) + "\n"


def figures(groups: dict[str, LabelTrials], ref: dict, out: Path) -> list[str]:
    """fidelity_curves.png (our mean behaviour curves with a 95 % band, the authors' exact
    means dashed) and fidelity_interests.png (module interests, authors' quartiles shaded)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .figures import COLOURS
    written = []
    conds = sorted({g.condition for g in groups.values()} & reference_conditions(ref, "curves"))
    if conds:
        fig, axes = plt.subplots(len(conds), 3, figsize=(13, 3.2 * len(conds)), squeeze=False)
        for i, cond in enumerate(conds):
            labels = [g for g in groups.values() if g.condition == cond]
            n = max(g.n for g in labels)
            for j, name in enumerate(CATEGORIES):
                ax = axes[i, j]
                theirs = ref[f"{cond}/{name}"]
                keep = ref["iterations"] < n
                ax.plot(ref["iterations"][keep], theirs[keep], "k--", lw=1.2, label="authors (100 trials)")
                for k, g in enumerate(labels):
                    pct = np.stack(g.pct)[:, j]
                    x = np.arange(pct.shape[1]) * BIN
                    mean = pct.mean(axis=0)
                    half = 1.96 * pct.std(axis=0, ddof=1) / np.sqrt(len(pct)) if len(pct) > 1 else 0 * mean
                    colour = COLOURS[name] if k == 0 else plt.cm.tab10(k + 3)
                    ax.plot(x, mean, color=colour, lw=1.2, label=f"{g.label} ({len(pct)} trials)")
                    ax.fill_between(x, mean - half, mean + half, color=colour, alpha=0.2, lw=0)
                ax.set_title(f"{cond}: {name}")
                ax.set_xlabel("iterations")
                ax.set_ylabel("% of iterations")
                ax.legend(fontsize=7)
        fig.tight_layout()
        path = out / "fidelity_curves.png"
        fig.savefig(path, dpi=120)
        plt.close(fig)
        written.append(path.name)
    conds = sorted({g.condition for g in groups.values() if g.interests} & reference_conditions(ref, "interests"))
    if conds:
        fig, axes = plt.subplots(len(conds), 6, figsize=(18, 3 * len(conds)), squeeze=False)
        it = ref["interests/iterations"]
        for i, cond in enumerate(conds):
            labels = [g for g in groups.values() if g.condition == cond]
            n = max(g.n for g in labels)
            keep = it < n
            for m in range(6):
                ax = axes[i, m]
                ax.fill_between(it[keep], ref[f"interests/{cond}/q25"][m][keep], ref[f"interests/{cond}/q75"][m][keep],
                                color="0.8", lw=0, label="authors: quartiles")
                ax.plot(it[keep], ref[f"interests/{cond}/mean"][m][keep], "k--", lw=1, label="authors: mean")
                for k, g in enumerate(labels):
                    x = np.stack(g.interests)[:, m]
                    ax.plot(np.arange(x.shape[1]) * INTEREST_EVERY, x.mean(axis=0), color=plt.cm.tab10(k),
                            lw=1, label=f"{g.label} ({len(x)})")
                ax.set_title(f"{cond}: module {m + 1}", fontsize=9)
                ax.tick_params(labelsize=7)
            axes[i, 0].legend(fontsize=6)
        fig.tight_layout()
        path = out / "fidelity_interests.png"
        fig.savefig(path, dpi=120)
        plt.close(fig)
        written.append(path.name)
    return written


def owned(out: Path) -> set[str]:
    """The files of an earlier comparison in ``out`` (its fidelity.json lists its figures)."""
    old = read_json_dict(out / "fidelity.json")
    if old is None or not {"labels", "figures"} <= set(old) or not isinstance(old["figures"], list):
        return set()
    return {"fidelity.md", "fidelity.json", *old["figures"]}


def _nothing_to_compare(groups: dict[str, LabelTrials], result: dict, ref: dict) -> str | None:
    """Why no row has anything of the authors' beside it, or None if some row has."""
    if any(row["authors"] for r in result.values() for row in r["behaviour"]) or \
            any(r["interests"] for r in result.values()):
        return None
    curves, interests = reference_conditions(ref, "curves"), reference_conditions(ref, "interests")
    first_b, first_i = BEHAVIOUR_WINDOWS[0], INTEREST_WINDOWS[0]
    why = []
    for label, g in groups.items():
        windows = ([f"{_fmt_window(first_b)} for behaviour"] if g.condition in curves else []) + \
                  ([f"{_fmt_window(first_i)} for interests"] if g.condition in interests else [])
        if not windows:
            why.append(f"{label}: the authors published no data of condition {g.condition}")
        else:
            why.append(f"{label}: {g.n} episodes, shorter than the first window ({', '.join(windows)})")
    return ("nothing to compare with the authors' trials:\n  " + "\n  ".join(why) +
            f"\n(their mean curves: {', '.join(sorted(curves))}; their module interests: "
            f"{', '.join(sorted(interests))}; a window counts once the trials cover all of it)")


def fidelity(run_dir: str | os.PathLike, out: str | os.PathLike | None = None, overwrite: bool = False) -> dict:
    """Compare every configuration under ``run_dir`` with the authors' data; write
    fidelity.md, fidelity.json and the figures into ``out`` (default: ``run_dir``).
    Returns the result. ValueError, with nothing written, where no trial has anything to
    compare (too short for every window, or conditions the authors did not publish);
    files of ``out`` that are not an earlier comparison's are replaced only with
    ``overwrite``."""
    out = Path(out or run_dir)
    check_folder(out, "the comparison's folder")
    check_replaceable(out, FIDELITY_FILES, owned(out), "the comparison's folder", overwrite)
    groups = collect(run_dir)
    ref = load_reference()
    result = compare(groups, ref)
    why = _nothing_to_compare(groups, result, ref)
    if why:
        raise ValueError(why)
    out.mkdir(parents=True, exist_ok=True)
    files = figures(groups, ref, out)
    text = markdown(result).encode()
    write_atomic(out / "fidelity.md", lambda f: f.write(text))
    write_json_atomic(out / "fidelity.json", {"labels": result, "figures": files})
    return result
