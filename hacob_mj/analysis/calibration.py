"""The overlapping-waves rule against the authors' verdicts (reference data): agreement,
cross-validation, the rule's bias per condition, and its robustness to digitisation noise.

``agreement(ref)``: overall and per-condition agreement, and accepted counts against the
authors', of the rule as it is.

``cross_validate(ref)``: the rule's free parameters (window, step, half level; ``GRID``)
are chosen on the training trials of each fold and the chosen rule judges the held-out
trials. Folds: leave one condition out (train on five conditions, test on the sixth),
halves of each condition (the reference's odd trials 1, 5, 9, .. against 3, 7, 11, ..)
and stratified 5-fold (10 trials of each condition per fold, ``REPEATS`` shuffles). The
choice on the training trials minimises disagreements plus the per-condition count
errors (Table 1 reports counts); ties go to the setting nearest the default.

``bias(cv)``: the held-out count minus the authors' count per condition, from the
5-fold folds, per 100 trials with its spread over folds; ``BIAS_FILE`` holds it for the
report (``expected_bias``).
"""
from __future__ import annotations

import itertools
import json
from pathlib import Path

import numpy as np

from ..fileio import write_json_atomic
from . import waves
from .waves import fill_hidden, judge, judged_curves

GRID = {"window": (1000.0, 2000.0, 3000.0), "step": (10.0, 15.0, 20.0), "half_level": (0.3, 0.5, 0.7)}
DEFAULT = {"window": waves.WAVES_WINDOW, "step": waves.WAVES_STEP, "half_level": waves.HALF}
# the rule's form before its cross-validation (docs/waves-calibration.md): window means, no running median,
# the rise itself judged for abrupt changes
BEFORE = {"statistic": "mean", "spike": 1, "rise_steps": 0}
FOLDS, REPEATS, SEED = 5, 20, 0
NOISE = 5.0       # percentage points: the digitisation noise of the robustness check
BIAS_FILE = Path(__file__).with_name("waves_bias.json")
COMMAND = ("python -m hacob_mj.analysis.calibration ../shared/reference/waves_calibration.npz "
           "--figure docs/waves-calibration.png --bias hacob_mj/analysis/waves_bias.json")


def load_reference(path) -> dict[str, np.ndarray]:
    with np.load(path, allow_pickle=False) as data:
        ref = {k: data[k] for k in data.files}
    missing = {"iterations", "condition", "trial", "label", "hand", "stick", "object"} - set(ref)
    if missing:
        raise ValueError(f"{path}: calibration data lacks {sorted(missing)}")
    return ref


def filled(ref: dict[str, np.ndarray]) -> np.ndarray:
    """The reference curves with hidden parts filled, shape (trials, 3, points)."""
    x = ref["iterations"]
    return np.array([fill_hidden(ref["hand"][i], ref["stick"][i], ref["object"][i], x)
                     for i in range(ref["label"].shape[0])])


def settings() -> list[dict]:
    return [dict(zip(GRID, v)) for v in itertools.product(*GRID.values())]


def verdict_table(ref: dict[str, np.ndarray], curves: np.ndarray | None = None, form: dict | None = None,
                  grid: list[dict] | None = None) -> np.ndarray:
    """Verdicts of every setting of ``grid`` (default: all of GRID) on every trial, shape
    (settings, trials); ``form`` gives the rule's other keywords (e.g. BEFORE)."""
    x = ref["iterations"]
    curves = filled(ref) if curves is None else curves
    form = form or {}
    unknown = set(form) - {"spike", "statistic", "rise_steps"}
    if unknown:
        raise ValueError(f"verdict_table: unknown form keywords {sorted(unknown)}")
    grid = settings() if grid is None else grid
    read = {"spike": form.get("spike", waves.SPIKE), "statistic": form.get("statistic", waves.STATISTIC)}
    rise_steps = form.get("rise_steps", waves.RISE_STEPS)
    out = np.zeros((len(grid), len(curves)), dtype=bool)
    for window in dict.fromkeys(p["window"] for p in grid):
        judged = [judged_curves(x, c[1], c[2], window=window, **read) for c in curves]
        for j, p in enumerate(grid):
            if p["window"] == window:
                out[j] = [judge(*jc, step=p["step"], half_level=p["half_level"], rise_steps=rise_steps)["valid"]
                          for jc in judged]
    return out


def rule_verdicts(ref: dict[str, np.ndarray], curves: np.ndarray | None = None, form: dict | None = None,
                  **params) -> np.ndarray:
    """The verdicts of one setting (default: the rule as it is)."""
    return verdict_table(ref, curves, form, [{**DEFAULT, **params}])[0]


def _per_condition(verdicts: np.ndarray, label: np.ndarray, cond: np.ndarray, mask: np.ndarray) -> dict:
    return {name: {"trials": int((mask & (cond == name)).sum()),
                   "accepted": int(verdicts[mask & (cond == name)].sum()),
                   "authors": int(label[mask & (cond == name)].sum())}
            for name in dict.fromkeys(cond.tolist()) if (mask & (cond == name)).any()}


def agreement(ref: dict[str, np.ndarray], verdicts: np.ndarray | None = None) -> dict:
    verdicts = rule_verdicts(ref) if verdicts is None else verdicts
    label = ref["label"].astype(bool)
    cond = ref["condition"].astype(str)
    per = _per_condition(verdicts, label, cond, np.ones_like(label))
    for name, c in per.items():
        c["agreement"] = float((verdicts[cond == name] == label[cond == name]).mean())
    return {"trials": int(label.size), "agreement": float((verdicts == label).mean()), "conditions": per}


def choose(table: np.ndarray, label: np.ndarray, cond: np.ndarray, train: np.ndarray, grid: list[dict]) -> int:
    """The setting that fits the training trials best: fewest disagreements plus
    per-condition count errors; ties go to the setting nearest DEFAULT, then grid order."""
    def key(j):
        v = table[j]
        errors = int((v[train] != label[train]).sum())
        counts = sum(abs(int(v[m].sum()) - int(label[m].sum()))
                     for m in (train & (cond == c) for c in dict.fromkeys(cond.tolist())))
        return errors + counts, sum(grid[j][k] != DEFAULT[k] for k in DEFAULT), j
    return min(range(len(grid)), key=key)


def folds(ref: dict[str, np.ndarray], repeats: int = REPEATS, seed: int = SEED):
    """(scheme, fold name, held-out mask) of every fold of the three schemes."""
    cond = ref["condition"].astype(str)
    trial = ref["trial"].astype(int)
    for name in dict.fromkeys(cond.tolist()):
        yield "leave one condition out", name, cond == name
    alternate = (trial // 2) % 2 == 1      # the reference's odd trials: 3, 7, 11, .. against 1, 5, 9, ..
    yield "halves", "trials 1, 5, 9, ..", ~alternate
    yield "halves", "trials 3, 7, 11, ..", alternate
    rng = np.random.default_rng(seed)
    for r in range(repeats):
        fold = np.zeros(cond.shape[0], dtype=int)
        for name in dict.fromkeys(cond.tolist()):
            idx = np.flatnonzero(cond == name)
            fold[rng.permutation(idx)] = np.arange(idx.size) % FOLDS
        for f in range(FOLDS):
            yield f"{FOLDS}-fold", f"repeat {r + 1} fold {f + 1}", fold == f


def cross_validate(ref: dict[str, np.ndarray], form: dict | None = None, repeats: int = REPEATS,
                   seed: int = SEED, curves: np.ndarray | None = None) -> dict:
    """Held-out per-condition counts (rule vs authors) of every fold; see the module
    docstring. ``form``: the rule's other keywords (default: the rule as it is)."""
    grid = settings()
    table = verdict_table(ref, curves, form, grid)
    label = ref["label"].astype(bool)
    cond = ref["condition"].astype(str)
    out: dict[str, list] = {}
    for scheme, name, test in folds(ref, repeats, seed):
        j = choose(table, label, cond, ~test, grid)
        out.setdefault(scheme, []).append({
            "fold": name, "chosen": grid[j], "agreement": float((table[j, test] == label[test]).mean()),
            "conditions": _per_condition(table[j], label, cond, test)})
    return out


def worst(cv_folds: list[dict]) -> dict[str, int]:
    """Largest |held-out count - authors' count| per condition over folds."""
    out: dict[str, int] = {}
    for f in cv_folds:
        for name, c in f["conditions"].items():
            out[name] = max(out.get(name, 0), abs(c["accepted"] - c["authors"]))
    return out


def bias(cv: dict, form: dict | None = None) -> dict:
    """The rule's held-out bias per condition (rule count minus authors' count) from the
    5-fold folds: per 100 trials, with the spread over folds scaled to 100 trials."""
    scheme = f"{FOLDS}-fold"
    per: dict[str, list[tuple[int, int]]] = {}
    for f in cv[scheme]:
        for name, c in f["conditions"].items():
            per.setdefault(name, []).append((c["accepted"] - c["authors"], c["trials"]))
    loco = {f["fold"]: f["conditions"][f["fold"]] for f in cv["leave one condition out"]}
    conditions = {}
    for name, rows in per.items():
        d = np.array([r[0] for r in rows], dtype=float)
        n = float(np.mean([r[1] for r in rows]))
        conditions[name] = {
            "fold_trials": n, "folds": int(d.size),
            "bias_per_100": round(100.0 * d.mean() / n, 2),
            "sd_per_100": round(float(d.std(ddof=1)) * np.sqrt(100.0 / n), 2) if d.size > 1 else None,
            "leave_one_condition_out": {"trials": loco[name]["trials"], "accepted": loco[name]["accepted"],
                                        "authors": loco[name]["authors"]} if name in loco else None}
    return {
        "about": ("Held-out bias of the overlapping-waves rule against the authors' verdicts on 300 of "
                  "their trials: rule count minus authors' count per 100 trials, mean over the folds of "
                  f"a stratified {FOLDS}-fold cross-validation repeated {REPEATS} times (seed {SEED}); "
                  "sd_per_100: the spread over those folds, scaled to 100 trials (sd of a fold's "
                  "difference x sqrt(100 / fold_trials)). For n trials: bias x n / 100, sd x sqrt(n / 100)."),
        "command": COMMAND,
        "rule": {**DEFAULT, "spike": waves.SPIKE, "rise_steps": waves.RISE_STEPS, "statistic": waves.STATISTIC,
                 **(form or {})},
        "conditions": conditions,
    }


def load_bias(path=BIAS_FILE) -> dict:
    with open(path) as fh:
        return json.load(fh)


def expected_bias(condition: str, trials: int, data: dict | None = None) -> tuple[float, float] | None:
    """(bias, sd) of the rule's count for ``trials`` trials of ``condition`` (None where the
    authors' data has no such condition): what to print beside Table 1."""
    c = (data or load_bias())["conditions"].get(condition)
    if c is None:
        return None
    return c["bias_per_100"] * trials / 100.0, float((c["sd_per_100"] or 0.0) * np.sqrt(trials / 100.0))


def noise_shift(ref: dict[str, np.ndarray], form: dict | None = None, sigma: float = NOISE, draws: int = 6,
                seed: int = SEED, curves: np.ndarray | None = None) -> dict[str, dict[str, float]]:
    """How far the rule's per-condition counts move when Gaussian noise of ``sigma`` points
    is added to every digitised stick and object point (a second digitisation, in effect):
    mean and largest shift over ``draws``."""
    curves = filled(ref) if curves is None else curves
    cond = ref["condition"].astype(str)
    names = list(dict.fromkeys(cond.tolist()))
    base = rule_verdicts(ref, curves, form)
    rng = np.random.default_rng(seed)
    shifts = []
    for _ in range(draws):
        noisy = curves.copy()
        noisy[:, 1:] = np.clip(noisy[:, 1:] + rng.normal(0.0, sigma, noisy[:, 1:].shape), 0.0, 100.0)
        v = rule_verdicts(ref, noisy, form)
        shifts.append([int(v[cond == c].sum()) - int(base[cond == c].sum()) for c in names])
    a = np.array(shifts)
    return {c: {"mean": float(a[:, k].mean()), "largest": int(np.abs(a[:, k]).max())} for k, c in enumerate(names)}


def halving_floor(ref: dict[str, np.ndarray], form: dict | None = None, draws: int = 2000, seed: int = SEED,
                  curves: np.ndarray | None = None) -> float:
    """How often the rule as it is, with nothing chosen on the trials, is within 3 of the
    authors in every condition of both halves of a random stratified halving: what the
    authors' own verdicts leave this rule on folds of 25 trials per condition, before any
    choosing on 150 trials makes it worse."""
    v = rule_verdicts(ref, curves, form)
    label = ref["label"].astype(bool)
    cond = ref["condition"].astype(str)
    rng = np.random.default_rng(seed)
    ok = 0
    for _ in range(draws):
        half = np.zeros(cond.shape[0], dtype=bool)
        for name in dict.fromkeys(cond.tolist()):
            idx = rng.permutation(np.flatnonzero(cond == name))
            half[idx[: idx.size // 2]] = True
        ok += all(abs(int(v[m & (cond == c)].sum()) - int(label[m & (cond == c)].sum())) <= 3
                  for m in (half, ~half) for c in dict.fromkeys(cond.tolist()))
    return ok / draws


def plot(ref: dict[str, np.ndarray], result: dict, cv: dict, cv_before: dict, path) -> None:
    """Calibration figure: accepted counts per condition (authors, rule, rule chosen
    without the condition), the held-out count errors of the 5-fold folds before and
    after the cross-validation, and example trials with the curves as the rule reads them."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    curves = filled(ref)
    verdicts = rule_verdicts(ref, curves)
    before = rule_verdicts(ref, curves, BEFORE)
    label = ref["label"].astype(bool)
    cond = ref["condition"].astype(str)
    x = ref["iterations"]
    fig = plt.figure(figsize=(14, 7.5))
    grid = fig.add_gridspec(2, 4)
    ax = fig.add_subplot(grid[0, :2])
    names = list(result["conditions"])
    pos = np.arange(len(names))
    loco = {f["fold"]: f["conditions"][f["fold"]]["accepted"] for f in cv["leave one condition out"]}
    ax.bar(pos - 0.27, [result["conditions"][c]["authors"] for c in names], 0.27, label="authors")
    ax.bar(pos, [result["conditions"][c]["accepted"] for c in names], 0.27, label="rule")
    ax.bar(pos + 0.27, [loco[c] for c in names], 0.27, label="rule chosen without this condition")
    for p, c in zip(pos, names):
        ax.text(p, 51, f"{100 * result['conditions'][c]['agreement']:.0f} %", ha="center", fontsize=8)
    ax.set_xticks(pos, names, fontsize=8)
    ax.set_ylim(0, 56)
    ax.set_ylabel("trials meeting the criteria (of 50)")
    ax.set_title(f"Accepted per condition; agreement {100 * result['agreement']:.1f} % overall "
                 "(per condition above the bars)", fontsize=9)
    ax.legend(fontsize=8, loc="center left")
    ax = fig.add_subplot(grid[0, 2:])
    scheme = f"{FOLDS}-fold"
    rng = np.random.default_rng(SEED)
    for shift, run, colour, text in ((-0.17, cv_before, "#7f7f7f", "before"), (0.17, cv, "#d62728", "after")):
        for k, c in enumerate(names):
            d = np.array([f["conditions"][c]["accepted"] - f["conditions"][c]["authors"] for f in run[scheme]])
            ax.scatter(k + shift + rng.uniform(-0.08, 0.08, d.size), d + rng.uniform(-0.15, 0.15, d.size),
                       s=5, color=colour, alpha=0.4, label=text if k == 0 else None)
            ax.plot([k + shift - 0.12, k + shift + 0.12], [d.mean()] * 2, color=colour, lw=2)
    ax.axhspan(-3, 3, color="#2ca02c", alpha=0.08)
    ax.axhline(0, color="k", lw=0.5)
    ax.set_xticks(pos, names, fontsize=8)
    ax.set_ylabel("held-out rule - authors (trials of 10)")
    ax.set_title(f"Held-out count error of each {FOLDS}-fold fold ({len(cv[scheme])} folds, bars: mean); "
                 "band: within 3", fontsize=9)
    ax.legend(fontsize=8, loc="lower left", markerscale=3)
    hmr = np.char.startswith(cond, "H-")
    kinds = (("agree: accepted", verdicts & label),
             ("accepted now, rejected before (steep rise)", verdicts & label & ~before & (cond == "H-P-AMB")),
             ("rule accepts, authors reject", verdicts & ~label & hmr), ("rule rejects, authors accept", ~verdicts & label))
    for k, (title, mask) in enumerate(kinds):
        ax = fig.add_subplot(grid[1, k])
        idx = np.flatnonzero(mask)
        if idx.size == 0:
            ax.set_axis_off()
            continue
        i = int(idx[0])
        for row, colour in zip(curves[i], ("#2ca02c", "#1f77b4", "#d62728")):
            ax.plot(x, row, color=colour, lw=0.6, alpha=0.5)
        t, ms, mo = judged_curves(x, curves[i][1], curves[i][2])
        for m, colour in ((ms, "#1f77b4"), (mo, "#d62728")):
            ax.step(t, m, where="mid", color=colour, lw=1.2)
        c = judge(t, ms, mo)
        for key, colour in (("stick_rise", "#1f77b4"), ("object_rise", "#d62728")):
            if c.get(key) is not None:
                ax.axvline(c[key], color=colour, ls=":", lw=1)
        failed = [n for n in ("levels", "order", "smooth") if not c[n]]
        ax.set_title(f"{title}\n{ref['condition'][i]} trial {ref['trial'][i]}"
                     + (f" (fails: {', '.join(failed)})" if failed else ""), fontsize=8)
        ax.set_ylim(0, 100)
        ax.set_xticks([0, 50_000, 100_000], ["0", "50k", "100k"])
        ax.set_xlabel("iterations (thin: digitised curves; steps: as the rule reads them)", fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _fold_table(rows: list[dict], names: list[str]) -> list[str]:
    lines = ["| held-out fold | chosen (window, step, half) | " + " | ".join(names) + " | agreement |",
             "| --- | --- |" + " ---: |" * (len(names) + 1)]
    for f in rows:
        cells = [f"{f['conditions'][n]['accepted']} / {f['conditions'][n]['authors']}" if n in f["conditions"]
                 else "" for n in names]
        ch = f["chosen"]
        lines.append(f"| {f['fold']} | {ch['window']:g}, {ch['step']:g}, {ch['half_level']:g} | "
                     + " | ".join(cells) + f" | {100 * f['agreement']:.1f} % |")
    return lines


def summary_lines(ref: dict[str, np.ndarray], cv: dict) -> list[str]:
    """Markdown tables of the folds (the first 5-fold repetition in full, then the worst
    count error over all repetitions)."""
    names = list(dict.fromkeys(ref["condition"].astype(str).tolist()))
    lines = []
    for scheme, rows in cv.items():
        shown = rows if scheme != f"{FOLDS}-fold" else rows[:FOLDS]
        lines += [f"{scheme} (cells: held-out trials accepted by the rule / by the authors)", ""]
        lines += _fold_table(shown, names) + [""]
        w = worst(rows)
        lines.append(f"largest |rule - authors| over all {len(rows)} folds: "
                     + ", ".join(f"{n} {w[n]}" for n in names)
                     + f"; held-out agreement {100 * np.mean([f['agreement'] for f in rows]):.1f} % (mean over folds)")
        lines.append("")
    return lines


def main(argv=None) -> int:
    """``python -m hacob_mj.analysis.calibration REFERENCE.npz [--json OUT] [--figure OUT.png]
    [--bias OUT.json] [--before]``"""
    import argparse

    p = argparse.ArgumentParser(description=main.__doc__)
    p.add_argument("reference")
    p.add_argument("--json", help="write agreement, folds and bias here")
    p.add_argument("--figure", help="write the calibration figure here")
    p.add_argument("--bias", help="write the rule's held-out bias per condition here (waves_bias.json)")
    p.add_argument("--before", action="store_true", help="judge the rule's form before the cross-validation")
    args = p.parse_args(argv)
    ref = load_reference(args.reference)
    form = BEFORE if args.before else None
    curves = filled(ref)
    result = agreement(ref, rule_verdicts(ref, curves, form))
    cv = cross_validate(ref, form, curves=curves)
    held_out = bias(cv, form)
    noise = noise_shift(ref, form, curves=curves)
    print(f"rule{' (before)' if form else ''}: agreement {100 * result['agreement']:.1f} % of {result['trials']} trials")
    for name, c in result["conditions"].items():
        b = held_out["conditions"][name]
        print(f"  {name:<12} agreement {100 * c['agreement']:5.1f} %  accepted {c['accepted']:2d} "
              f"(authors {c['authors']:2d})  held-out bias {b['bias_per_100']:+.1f} per 100 (sd {b['sd_per_100']:.1f})"
              f"  noise {NOISE:g}: shift {noise[name]['mean']:+.1f} (largest {noise[name]['largest']})")
    within = np.mean([all(abs(c["accepted"] - c["authors"]) <= 3 for c in f["conditions"].values())
                      for f in cv[f"{FOLDS}-fold"]])
    print(f"  {FOLDS}-fold folds within 3 of the authors in every condition: {100 * within:.0f} %; "
          f"the rule as it is, on random halves: {100 * halving_floor(ref, form, curves=curves):.0f} %")
    print()
    print("\n".join(summary_lines(ref, cv)))
    if args.json:
        write_json_atomic(args.json, {"agreement": result, "cross_validation": cv, "bias": held_out, "noise": noise})
    if args.bias:
        write_json_atomic(args.bias, held_out)
    if args.figure:
        plot(ref, result, cv, cross_validate(ref, BEFORE, curves=curves) if not form else cv, args.figure)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
