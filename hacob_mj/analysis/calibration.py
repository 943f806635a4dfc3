"""Agreement of the overlapping-waves rule with the authors' verdicts (reference data).

``agreement(path)`` reads a calibration file (arrays iterations, condition, label, hand,
stick, object; NaN where a curve was hidden) and reports overall and per-condition
agreement, and per-condition accepted counts against the authors'.

``robustness(ref)`` checks that the rule is not fitted to this sample: the window and
step are chosen from a small grid on one part of the trials and judged on the other
(even vs odd halves of each condition, and leave-one-condition-out), and the agreement of
the neighbouring settings is listed.
"""
from __future__ import annotations

import itertools

import numpy as np

from . import waves
from .waves import criteria, fill_hidden

GRID = {"window": (1000.0, 2000.0, 3000.0), "step": (10.0, 15.0, 20.0), "half_level": (0.3, 0.5, 0.7)}


def load_reference(path) -> dict[str, np.ndarray]:
    with np.load(path, allow_pickle=False) as data:
        return {k: data[k] for k in data.files}


def filled(ref: dict[str, np.ndarray]) -> np.ndarray:
    """The reference curves with hidden parts filled, shape (trials, 3, points)."""
    x = ref["iterations"]
    return np.array([fill_hidden(ref["hand"][i], ref["stick"][i], ref["object"][i], x)
                     for i in range(ref["label"].shape[0])])


def rule_verdicts(ref: dict[str, np.ndarray], curves: np.ndarray | None = None, **params) -> np.ndarray:
    x = ref["iterations"]
    curves = filled(ref) if curves is None else curves
    return np.array([criteria(x, *c, **params)["valid"] for c in curves], dtype=bool)


def agreement(ref: dict[str, np.ndarray], verdicts: np.ndarray | None = None) -> dict:
    verdicts = rule_verdicts(ref) if verdicts is None else verdicts
    label = ref["label"].astype(bool)
    cond = ref["condition"].astype(str)
    per = {}
    for name in dict.fromkeys(cond.tolist()):
        m = cond == name
        per[name] = {"trials": int(m.sum()), "agreement": float((verdicts[m] == label[m]).mean()),
                     "accepted": int(verdicts[m].sum()), "accepted_by_authors": int(label[m].sum())}
    return {"trials": int(label.size), "agreement": float((verdicts == label).mean()), "conditions": per}


def robustness(ref: dict[str, np.ndarray]) -> dict:
    """Out-of-sample agreement of the rule with its parameters chosen on the other part."""
    curves = filled(ref)
    label = ref["label"].astype(bool)
    cond = ref["condition"].astype(str)
    trial = ref["trial"].astype(int)
    settings = [dict(zip(GRID, v)) for v in itertools.product(*GRID.values())]
    verdicts = np.array([rule_verdicts(ref, curves, **p) for p in settings])   # (settings, trials)
    hits = verdicts == label[None]

    def chosen(train):
        return int(np.argmax(hits[:, train].mean(axis=1)))

    out = {"grid": {k: list(v) for k, v in GRID.items()}, "splits": {}}
    odd = (trial // 2) % 2 == 1   # alternate the reference's odd trial numbers: 1, 5, 9.. vs 3, 7, 11..
    for name, test in (("half A (trials 3, 7, 11, ..)", odd), ("half B (trials 1, 5, 9, ..)", ~odd)):
        j = chosen(~test)
        out["splits"][name] = {"chosen": settings[j], "agreement": float(hits[j, test].mean())}
    loco = {}
    for name in dict.fromkeys(cond.tolist()):
        test = cond == name
        j = chosen(~test)
        loco[name] = {"chosen": settings[j], "agreement": float(hits[j, test].mean()),
                      "accepted": int(verdicts[j, test].sum()), "accepted_by_authors": int(label[test].sum())}
    out["leave_one_condition_out"] = loco
    default = {"window": waves.WINDOW, "step": waves.STEP, "half_level": waves.HALF}
    out["neighbours"] = [{**p, "agreement": float(hits[j].mean())} for j, p in enumerate(settings)
                         if sum(p[k] != default[k] for k in p) <= 1]
    return out


def plot(ref: dict[str, np.ndarray], result: dict, robust: dict, path) -> None:
    """Calibration figure: accepted counts per condition (rule vs authors), agreement
    over the window x step grid, and one trial of each kind of (dis)agreement."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .waves import window_means

    curves = filled(ref)
    verdicts = rule_verdicts(ref, curves)
    label = ref["label"].astype(bool)
    x = ref["iterations"]
    fig = plt.figure(figsize=(14, 7.5))
    grid = fig.add_gridspec(2, 4)
    ax = fig.add_subplot(grid[0, :2])
    names = list(result["conditions"])
    pos = np.arange(len(names))
    ax.bar(pos - 0.2, [result["conditions"][c]["accepted_by_authors"] for c in names], 0.4, label="authors")
    ax.bar(pos + 0.2, [result["conditions"][c]["accepted"] for c in names], 0.4, label="rule")
    for p, c in zip(pos, names):
        ax.text(p, 51, f"{100 * result['conditions'][c]['agreement']:.0f} %", ha="center", fontsize=8)
    ax.set_xticks(pos, names, fontsize=8)
    ax.set_ylim(0, 56)
    ax.set_ylabel("trials meeting the criteria (of 50)")
    ax.set_title(f"Accepted per condition; agreement {100 * result['agreement']:.1f} % overall "
                 "(per condition above the bars)", fontsize=9)
    ax.legend(fontsize=8, loc="center left")
    ax = fig.add_subplot(grid[0, 2:])
    windows, steps = GRID["window"], GRID["step"]
    table = np.array([[100 * rule_verdicts(ref, curves, window=w, step=st).__eq__(label).mean()
                       for st in steps] for w in windows])
    im = ax.imshow(table, cmap="viridis", vmin=75, vmax=90, aspect="auto")
    for i in range(len(windows)):
        for j in range(len(steps)):
            ax.text(j, i, f"{table[i, j]:.1f}", ha="center", va="center", color="w", fontsize=9)
    ax.set_xticks(range(len(steps)), [f"{s:g}" for s in steps])
    ax.set_yticks(range(len(windows)), [f"{w:g}" for w in windows])
    ax.set_xlabel("abrupt step (points)")
    ax.set_ylabel("window (iterations)")
    ax.set_title("Agreement (%) around the chosen setting (2000, 15); half level 0.5", fontsize=9)
    fig.colorbar(im, ax=ax, fraction=0.04)
    kinds = (("agree: accepted", verdicts & label), ("agree: rejected", ~verdicts & ~label & np.char.startswith(ref["condition"].astype(str), "H-")),
             ("rule accepts, authors reject", verdicts & ~label), ("rule rejects, authors accept", ~verdicts & label))
    for k, (title, mask) in enumerate(kinds):
        ax = fig.add_subplot(grid[1, k])
        idx = np.flatnonzero(mask)
        if idx.size == 0:
            ax.set_axis_off()
            continue
        i = int(idx[0])
        for row, colour in zip(curves[i], ("#2ca02c", "#1f77b4", "#d62728")):
            ax.plot(x, row, color=colour, lw=0.6, alpha=0.5)
            t, m = window_means(x, row)
            ax.step(t, m, where="mid", color=colour, lw=1.2)
        c = criteria(x, *curves[i])
        for key, colour in (("stick_rise", "#1f77b4"), ("object_rise", "#d62728")):
            if c.get(key) is not None:
                ax.axvline(c[key], color=colour, ls=":", lw=1)
        failed = [n for n in ("levels", "order", "smooth") if not c[n]]
        ax.set_title(f"{title}\n{ref['condition'][i]} trial {ref['trial'][i]}"
                     + (f" (fails: {', '.join(failed)})" if failed else ""), fontsize=8)
        ax.set_ylim(0, 100)
        ax.set_xticks([0, 50_000, 100_000], ["0", "50k", "100k"])
        ax.set_xlabel("iterations (thin: digitised curves; steps: 2000-iteration means)", fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv=None) -> int:
    """``python -m hacob_mj.analysis.calibration REFERENCE.npz [--json OUT] [--figure OUT.png]``"""
    import argparse
    import json

    p = argparse.ArgumentParser(description=main.__doc__)
    p.add_argument("reference")
    p.add_argument("--json")
    p.add_argument("--figure")
    args = p.parse_args(argv)
    ref = load_reference(args.reference)
    result = agreement(ref)
    robust = robustness(ref)
    print(f"agreement {100 * result['agreement']:.1f} % of {result['trials']} trials")
    for name, c in result["conditions"].items():
        print(f"  {name:<12} agreement {100 * c['agreement']:5.1f} %  accepted {c['accepted']:2d} "
              f"(authors {c['accepted_by_authors']:2d})")
    for name, c in robust["splits"].items():
        print(f"  {name}: chosen on the other half {c['chosen']}, agreement {100 * c['agreement']:.1f} %")
    for name, c in robust["leave_one_condition_out"].items():
        print(f"  leave out {name:<12}: chosen {c['chosen']}, agreement {100 * c['agreement']:5.1f} %, "
              f"accepted {c['accepted']} (authors {c['accepted_by_authors']})")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"agreement": result, "robustness": robust}, fh, indent=2)
    if args.figure:
        plot(ref, result, robust, args.figure)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
