"""``hacob-mj list``: the worlds (with their dm_control tasks and Gymnasium environments),
the learner's conditions and curiosity rules, and the suites one can run."""
from __future__ import annotations

import textwrap


def add_parser(sub) -> None:
    p = sub.add_parser("list", help="show worlds, RL environments, conditions and suites",
                       description=__doc__.split("\n\n")[0])
    p.set_defaults(func=main)


def _describe(c) -> str:
    """A few words per condition, from its rules' summaries."""
    from ..agent import strategies
    if c.architecture == "flat":
        if c.motor_babbling:
            return "flat, random motor babbling"
        return "flat, random goal babbling" + (" in the whole outcome" if c.flat_outputs == "all" else "")
    return ", ".join(["hierarchical"] + [strategies.get(kind, getattr(c, kind).name).summary
                                         for kind in strategies.KINDS])


def _conditions() -> tuple[list[tuple[str, str]], str]:
    """(name, what it is) per condition, and the overridable fields with defaults (the
    rules' parameters are listed with the rules)."""
    import dataclasses
    from ..agent.conditions import CONDITIONS, KINDS
    rows = [(name, _describe(c)) for name, c in CONDITIONS.items()]
    conds = list(CONDITIONS.values())
    shared, varying = [], []
    for f in dataclasses.fields(conds[0]):
        values = {repr(getattr(c, f.name)) for c in conds}
        if f.name == "name" or f.name in KINDS:
            continue
        if len(values) == 1:
            shared.append(f"{f.name}={values.pop()}")
        else:
            varying.append(f.name)
    params = ", ".join(shared) + (f"; and the choices {', '.join(varying)}" if varying else "")
    return rows, params


def _rules(kind: str) -> str:
    """The registered rules of ``kind``, each with its parameters' defaults."""
    from ..agent import strategies
    out = []
    for name in strategies.names(kind):
        params = strategies.get(kind, name).params
        out.append(name + (f" ({', '.join(f'{p}={v.default!r}' for p, v in params.items())})" if params else ""))
    return "; ".join(out)


def _gym_environments() -> list[tuple[str, str]]:
    """(id, what it is), or one line saying how to install the optional extra."""
    try:
        from ..gym import ENVIRONMENTS
    except ImportError:
        return [("(not installed)", "pip install 'hacob-mj[gym]'")]
    return [(name, text) for name, (_, _, text) in ENVIRONMENTS.items()]


MIN_WIDTH = 24       # the name column; wider where a name is longer, so that no name runs into its text


def _table(rows) -> None:
    """Name and text in two columns, the first as wide as its longest name."""
    rows = list(rows)
    width = max([MIN_WIDTH, *(len(name) for name, _ in rows)])
    for name, text in rows:
        print(f"  {name:{width}s}  {text}".rstrip())


def main(args) -> int:
    from .. import envs
    from ..agent import strategies
    from ..agent.conditions import EXTRA
    from ..experiment.suite_file import load_suite, suite_names

    print("worlds ([the DMP set that turns their motor parameters into commands; their tags, "
          "hacob_mj.envs.tagged(TAG)]):")
    _table((name, f"[{envs.spec(name).dmp or 'no DMP'}; {', '.join(envs.tags(name)) or 'no tags'}] {text}")
           for name, text in envs.describe().items())
    print("dm_control tasks (hacob_mj.envs.dm_env(NAME)):")
    _table(envs.describe_dm_envs().items())
    print("Gymnasium environments (import hacob_mj.gym; gymnasium.make(ID)):")
    _table(_gym_environments())
    extra = {c.name for c in EXTRA}
    rows, params = _conditions()
    for heading, rows_here in (("conditions:", [r for r in rows if r[0] not in extra]),
                               ("conditions from the 2016 code's options that the paper did not use:",
                                [r for r in rows if r[0] in extra])):
        print(heading)
        _table(rows_here)
    if params:
        print("  overridable parameters (defaults, the same in every condition):")
        print(textwrap.fill(params, width=100, initial_indent="    ", subsequent_indent="    "))
    print("curiosity rules (the condition fields; hacob_mj.agent.strategies.register adds one), with their "
          "parameters' defaults:")
    print('    (set as model_babbling = { rule = "greedy", epsilon = 0.2 } in a suite\'s overrides, '
          "--set model_babbling.epsilon=0.2 on hacob-mj trial)")
    indent = " " * (2 + max([MIN_WIDTH, *(len(kind) for kind in strategies.KINDS)]) + 2)
    _table((kind, textwrap.fill(_rules(kind), width=100, initial_indent=indent,
                                subsequent_indent=indent)[len(indent):])
           for kind in strategies.KINDS)
    print("suites (hacob-mj run NAME, or a path to your own .toml):")
    suites = []
    for name in suite_names():
        try:
            s = load_suite(name)
        except (ValueError, KeyError) as err:
            suites.append((name, f"INVALID: {err}"))
            continue
        suites.append((name, f"{s.world}, {len(s.conditions)} conditions x {len(s.seeds)} trials x "
                             f"{s.iterations} iterations"))
        if s.description:
            suites.append(("", s.description))
    _table(suites)
    return 0
