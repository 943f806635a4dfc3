"""``hacob-mj list``: the worlds (with their dm_control tasks and Gymnasium environments),
the learner's conditions and the suites one can run."""
from __future__ import annotations

import textwrap


def add_parser(sub) -> None:
    p = sub.add_parser("list", help="show worlds, RL environments, conditions and suites")
    p.set_defaults(func=main)


def _conditions() -> tuple[list[tuple[str, str]], str]:
    """(name, what it is) per condition, and the overridable parameters with defaults."""
    import dataclasses
    from ..agent.conditions import CONDITIONS
    rows = []
    for name, c in CONDITIONS.items():
        if c.architecture == "flat":
            what = "flat, " + ("random motor babbling" if c.motor_babbling else "random goal babbling")
        else:
            what = (f"hierarchical, {c.model_babbling} model babbling, "
                    f"tool choice by {c.tool_choice}")
        rows.append((name, what))
    conds = list(CONDITIONS.values())
    shared, varying = [], []
    for f in dataclasses.fields(conds[0]):
        values = {repr(getattr(c, f.name)) for c in conds}
        if f.name == "name":
            continue
        if len(values) == 1:
            shared.append(f"{f.name}={values.pop()}")
        else:
            varying.append(f.name)
    params = ", ".join(shared) + (f"; and the choices {', '.join(varying)}" if varying else "")
    return rows, params


def _gym_environments() -> list[tuple[str, str]]:
    """(id, what it is), or one line saying how to install the optional extra."""
    try:
        from ..gym import ENVIRONMENTS
    except ImportError:
        return [("(not installed)", "pip install 'hacob-mj[gym]'")]
    return [(name, text) for name, (_, _, text) in ENVIRONMENTS.items()]


def main(args) -> int:
    from .. import envs
    from ..experiment.suite_file import load_suite, suite_names

    print("worlds:")
    for name, text in envs.describe().items():
        print(f"  {name:24s} {text}")
    print("dm_control tasks (hacob_mj.envs.dm_env(NAME)):")
    for name, text in envs.describe_dm_envs().items():
        print(f"  {name:24s} {text}")
    print("Gymnasium environments (import hacob_mj.gym; gymnasium.make(ID)):")
    for name, text in _gym_environments():
        print(f"  {name:28s} {text}")
    print("conditions:")
    rows, params = _conditions()
    for name, text in rows:
        print(f"  {name:24s} {text}".rstrip())
    if params:
        print("  overridable parameters (defaults, the same in every condition):")
        print(textwrap.fill(params, width=100, initial_indent="    ", subsequent_indent="    "))
    print("suites (hacob-mj run NAME, or a path to your own .toml):")
    for name in suite_names():
        try:
            s = load_suite(name)
        except (ValueError, KeyError) as err:
            print(f"  {name:24s} INVALID: {err}")
            continue
        shape = (f"{s.world}, {len(s.conditions)} conditions x {len(s.seeds)} trials x "
                 f"{s.iterations} iterations")
        print(f"  {name:24s} {shape}")
        if s.description:
            print(f"  {'':24s} {s.description}")
    return 0
