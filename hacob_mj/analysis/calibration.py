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
