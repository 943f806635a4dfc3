"""Speed of this working tree against an earlier commit, measured side by side in one run.

    .venv/bin/python scripts/bench_compare.py --base 700b2ed --out results/speed

The base commit's package, models and tasks are exported (``git archive``) to a
temporary folder; then each ``hacob-mj bench`` section of ``--runs`` runs from both trees
at the same time, each process pinned to its own core (``taskset``, when the machine has
two or more), so that both see the same machine state, and again with the cores swapped
(``--rounds 2``, the default: one core of a shared machine can be the slower one); the
best of the rounds is kept per side (highest rate, least time). Each run's figures are
written as JSON, and a Markdown table of before, after and their ratio is printed and
written to ``OUT/compare.md``. The same seeds run in both trees: a change meant to be neutral must
leave the outcomes alone, which ``hacob-mj trial`` and a byte comparison check, not this.

``--this-world OLD=NEW`` runs this tree's trials on world NEW where the base's run on OLD, for
a world that has been renamed since the base (the pydmps2014 worlds are the old defaults, to
the byte), so that both sides run the same trials:

    .venv/bin/python scripts/bench_compare.py --base fe9c6c4 --out /tmp/speed \
        --this-world planar_tools_kinematic=planar_tools_kinematic_pydmps2014 \
        --this-world planar_tools=planar_tools_pydmps2014
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RUNS = (
    "world learner --world-episodes 1000 --learner-sizes 100000 --learner-iterations 300",
    "trial --trial-env planar_tools --trial-condition H-P-AMB --trial-iterations 100000",
    "trial --trial-env planar_tools_kinematic --trial-condition F-RGB --trial-iterations 100000",
    "trial --trial-env planar_tools_kinematic --trial-condition H-P-AMB --trial-iterations 100000",
)
MAIN = "import sys; from hacob_mj.cli import main; sys.argv[0] = 'hacob-mj'; sys.exit(main())"


def export(commit: str, where: Path) -> None:
    """The package, models and tasks of ``commit`` into ``where``."""
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", "--format=tar", commit,
                              "hacob_mj", "models", "tasks", "pyproject.toml"],
                             check=True, capture_output=True).stdout
    with tempfile.TemporaryFile() as f:
        f.write(archive)
        f.seek(0)
        with tarfile.open(fileobj=f) as tar:
            tar.extractall(where, filter="data")


def start(tree: Path, args: str, json_path: Path, log: Path, core: int | None) -> subprocess.Popen:
    env = dict(os.environ, PYTHONPATH=str(tree), MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"))
    cmd = [sys.executable, "-c", MAIN, "bench", *args.split(), "--json", str(json_path)]
    if core is not None and shutil.which("taskset"):
        cmd = ["taskset", "-c", str(core), *cmd]
    return subprocess.Popen(cmd, env=env, cwd=tempfile.gettempdir(), stdout=log.open("w"),
                            stderr=subprocess.STDOUT)


def figures(result: dict) -> dict[str, float]:
    """The comparable numbers of one bench JSON, by name."""
    out = {}
    for section, rows in result.items():
        if not isinstance(rows, dict):
            continue
        if section == "trial":
            key = f"trial {rows.get('condition')} on {rows.get('env')}"
            out[f"{key}: seconds"] = rows["wall_time_s"]
            out[f"{key}: peak RSS MiB"] = rows["peak_rss_mib"]
            continue
        for name, row in rows.items():
            if not isinstance(row, dict):
                continue
            for field in ("episodes_per_s", "mean_ms", "share"):
                if field in row:
                    out[f"{section} {name}: {field}"] = row[field]
    return out


def this_tree_args(run: str, renames: dict[str, str]) -> str:
    """``run`` with each ``--trial-env OLD`` of ``renames`` naming its NEW world."""
    words = run.split()
    for k in range(len(words) - 1):
        if words[k] == "--trial-env" and words[k + 1] in renames:
            words[k + 1] = renames[words[k + 1]]
    return " ".join(words)


def best(results: list[dict], renames: dict[str, str] | None = None) -> dict[str, float]:
    """Per figure, the best of several rounds: the highest rate, the least time or memory.
    ``renames`` (OLD -> NEW): a figure of world NEW is named as OLD's, to pair with the base's."""
    rounds = [figures(r) for r in results]
    for new, old in {v: k for k, v in (renames or {}).items()}.items():
        rounds = [{name.replace(f" on {new}:", f" on {old}:"): v for name, v in r.items()} for r in rounds]
    out = {}
    for name in rounds[0]:
        values = [r[name] for r in rounds if name in r]
        out[name] = max(values) if name.endswith(("episodes_per_s", "share")) else min(values)
    return out


def table(pairs: list[tuple[list[dict], list[dict]]], base: str, renames: dict[str, str] | None = None) -> str:
    lines = [f"| figure | {base} | this tree | after / before |", "| --- | ---: | ---: | ---: |"]
    for old, new in pairs:
        a, b = best(old), best(new, renames)
        for name in a:
            if name in b and a[name]:
                lines.append(f"| {name} | {a[name]:.4g} | {b[name]:.4g} | {b[name] / a[name]:.2f} |")
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--base", required=True, help="the commit to compare with")
    parser.add_argument("--out", type=Path, required=True, help="folder for the JSON, logs and compare.md")
    parser.add_argument("--runs", nargs="+", default=list(RUNS),
                        help="bench argument strings, one run each (default: world+learner and three trials)")
    parser.add_argument("--rounds", type=int, default=2,
                        help="rounds per run, the cores swapped between rounds (default 2)")
    parser.add_argument("--this-world", action="append", default=[], metavar="OLD=NEW",
                        help="this tree runs world NEW where the base runs OLD (repeatable)")
    args = parser.parse_args(argv)
    if args.rounds < 1:
        parser.error("--rounds must be >= 1")
    renames = {}
    for item in args.this_world:
        old, sep, new = item.partition("=")
        if not (sep and old and new):
            parser.error(f"--this-world takes OLD=NEW, got {item!r}")
        renames[old] = new
    two_cores = (os.cpu_count() or 1) >= 2
    args.out = args.out.resolve()          # the benches run in a temporary folder
    args.out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        base_tree = Path(tmp)
        export(args.base, base_tree)
        pairs = []
        for i, run in enumerate(args.runs):
            rounds = {"base": [], "this": []}
            for r in range(args.rounds):
                sides = (("base", base_tree), ("this", ROOT))
                if r % 2:
                    sides = sides[::-1]                      # the other core for each side
                procs = []
                for core, (side, tree) in enumerate(sides):
                    json_path, log = args.out / f"{i}-{r}-{side}.json", args.out / f"{i}-{r}-{side}.log"
                    p = start(tree, run if side == "base" else this_tree_args(run, renames), json_path, log,
                              core if two_cores else None)
                    if not two_cores:
                        p.wait()
                    procs.append((side, p, json_path))
                if any(p.wait() for _, p, _ in procs):
                    print(f"bench {run!r} failed: see {args.out}/{i}-{r}-*.log", file=sys.stderr)
                    return 1
                for side, _, json_path in procs:
                    rounds[side].append(json.loads(json_path.read_text()))
            pairs.append((rounds["base"], rounds["this"]))
            print(f"done: bench {run}", flush=True)
    text = table(pairs, args.base, renames)
    worlds = "".join(f" --this-world {k}={v}" for k, v in renames.items())
    (args.out / "compare.md").write_text(f"Measured by `scripts/bench_compare.py --base {args.base}{worlds}`, "
                                         f"both trees at the same time, one core each, best of {args.rounds} "
                                         f"round(s) with the cores swapped.\n\n" + text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
