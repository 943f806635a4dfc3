"""``hacob-mj list``: the worlds, the learner's conditions and the suites one can run."""
from __future__ import annotations


def add_parser(sub) -> None:
    p = sub.add_parser("list", help="show worlds, conditions and suites")
    p.set_defaults(func=main)


def _conditions() -> list[tuple[str, str]]:
    try:
        from ..agent import conditions
    except ImportError as err:
        return [("(learner not available)", str(err))]
    describe = getattr(conditions, "describe", None)
    if callable(describe):
        return list(describe().items())
    return [(name, "") for name in conditions.CONDITIONS]


def main(args) -> int:
    from .. import envs
    from ..registry import load_suite, suite_names

    print("worlds:")
    for name, text in envs.describe().items():
        print(f"  {name:24s} {text}")
    print("conditions:")
    for name, text in _conditions():
        print(f"  {name:24s} {text}".rstrip())
    print("suites (hacob-mj run NAME, or a path to your own .toml):")
    for name in suite_names():
        try:
            s = load_suite(name)
        except (ValueError, KeyError, ImportError) as err:
            print(f"  {name:24s} INVALID: {err}")
            continue
        shape = (f"{s.world}, {len(s.conditions)} conditions x {len(s.seeds)} trials x "
                 f"{s.iterations} iterations")
        print(f"  {name:24s} {shape}")
        if s.description:
            print(f"  {'':24s} {s.description}")
    return 0
