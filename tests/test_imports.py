"""The package has no import cycles between its modules. Every edge counts: lazy imports
inside functions, imports under ``TYPE_CHECKING``, ``importlib.import_module`` calls, and
imports of and by a package's ``__init__`` (importing a submodule runs its packages'
``__init__`` first: ``module_graph`` says which)."""
import ast
import subprocess
import sys
from pathlib import Path

PKG = Path(__file__).resolve().parents[1] / "hacob_mj"


def module_graph() -> dict[str, set[str]]:
    """Module -> the modules its import statements run or read, anywhere in its text.

    ``import a.b.c`` and ``from a.b.c import x`` run the ``__init__`` of ``a`` and ``a.b``
    and then ``a.b.c``: each is an edge, but for the packages the importing module lies in
    (Python ran, or began, those before the module itself, so the statement runs none of
    their code). ``from a.b import c`` reads ``c`` from ``a.b``: an edge to the submodule
    ``a.b.c`` where there is one, else to ``a.b``, whose ``__init__`` defines the name (so
    a module that takes a name from its own package's ``__init__`` has that edge).
    ``importlib.import_module`` of a literal, or of an f-string, counts too: an edge to the
    module named, or to every module under the literal start of the f-string."""
    files = {}
    for f in PKG.rglob("*.py"):
        parts = list(f.relative_to(PKG.parent).with_suffix("").parts)
        files[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = f
    graph = {}
    for name, f in files.items():
        package = name if f.name == "__init__.py" else name.rpartition(".")[0]
        parts = package.split(".")
        inside = {".".join(parts[:i]) for i in range(1, len(parts) + 1)}   # began before this module

        def run(module: str) -> set[str]:
            """``module`` and the packages above it that importing it runs."""
            dotted = module.split(".")
            above = {".".join(dotted[:i]) for i in range(1, len(dotted))}
            return {module} | (above - inside)

        targets = set()
        for node in ast.walk(ast.parse(f.read_text())):
            if isinstance(node, ast.Import):
                for a in node.names:
                    targets |= run(a.name)
            elif isinstance(node, ast.ImportFrom):
                base = parts[: len(parts) - node.level + 1] if node.level else []
                module = ".".join(base + ([node.module] if node.module else []))
                targets |= run(module) - ({module} if module in inside else set())
                for a in node.names:
                    sub = f"{module}.{a.name}"
                    targets.add(sub if sub in files else module)
            elif (isinstance(node, ast.Call) and node.args
                  and getattr(node.func, "attr", getattr(node.func, "id", None)) == "import_module"):
                arg = node.args[0]
                if isinstance(arg, ast.Constant) and isinstance(arg.value, str):
                    targets |= run(arg.value)
                elif (isinstance(arg, ast.JoinedStr) and arg.values and isinstance(arg.values[0], ast.Constant)):
                    start = arg.values[0].value
                    for other in files:
                        if other.startswith(start):
                            targets |= run(other)
        graph[name] = {t for t in targets if t in files and t != name}
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components of more than one module (Tarjan)."""
    index, low, stack, found = {}, {}, [], []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = stack[stack.index(v):]
            del stack[stack.index(v):]
            if len(component) > 1:
                found.append(sorted(component))

    for v in graph:
        if v not in index:
            visit(v)
    return found


#: Edges that close a cycle the package still has, each with where it is to be cut. The
#: analysis's ``__init__`` imports its report lazily (``analyze``), the report reaches
#: trial_summary (through trial_measures), and trial_summary imports analysis modules, which
#: runs that ``__init__``: hacob_mj/analysis/ is to cut it (re-export ``analyze`` no more, say).
KNOWN_CYCLE_EDGES: dict = {}     # (module, imported): where; none today


def test_no_import_cycles():
    graph = module_graph()
    assert "hacob_mj.experiment.worker" in graph["hacob_mj.experiment.ray_executor"]   # the graph is read
    assert "hacob_mj.agent.strategies" in graph["hacob_mj.agent.architecture"]         # __init__ edges too
    assert "hacob_mj.agent" in graph["hacob_mj.experiment.plan"]                        # the packages run on the way
    assert "hacob_mj.experiment.trial" in graph["hacob_mj"]                             # and lazy ones
    assert "hacob_mj.commands.run" in graph["hacob_mj.cli"]                             # and import_module's
    assert "hacob_mj.agent.architecture" in graph["hacob_mj.agent"]                     # and PEP 562 ones
    cut = {a: graph[a] - {b for (x, b) in KNOWN_CYCLE_EDGES if x == a} for a in graph}
    assert cycles(cut) == []
    for (a, b), where in KNOWN_CYCLE_EDGES.items():     # each still there, still closing a cycle
        assert b in graph[a] and a in reachable(graph, [b]), \
            f"{a} -> {b} ({where}) closes no cycle any more: take it out of KNOWN_CYCLE_EDGES"


def test_the_curiosity_rules_import_no_learner():
    """The rules' registry is what a user's rule module imports: it imports neither the
    learner nor the conditions (they import it), in the graph and when imported."""
    graph = module_graph()
    learner = {"hacob_mj.agent.architecture", "hacob_mj.agent.conditions", "hacob_mj.agent.modules",
               "hacob_mj.agent.sensorimotor"}
    assert reachable(graph, ["hacob_mj.agent.strategies"]) & learner == set()
    assert "hacob_mj.agent.strategies" in reachable(graph, ["hacob_mj.agent.architecture"])
    code = ("import sys; from hacob_mj.agent import strategies; strategies.get('model_babbling', 'greedy'); "
            "print(sorted(m for m in sys.modules if m.startswith('hacob_mj.agent.')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         cwd=PKG.parent).stdout
    loaded = set(eval(out))
    assert "hacob_mj.agent.strategies.registry" in loaded and loaded & learner == set(), loaded


def test_a_trial_worker_imports_neither_scipy_stats_nor_matplotlib():
    """A worker process imports what a trial and its summary need, nothing of the report:
    scipy.stats alone took about a second of every worker's start."""
    code = ("import sys, tempfile; from hacob_mj.experiment.worker import execute, DEFAULT_TRIAL; "
            "from hacob_mj.experiment.plan import TrialTask; "
            "r = execute(TrialTask('H-P-AMB', 'H-P-AMB', {}, 'planar_tools_kinematic', 0, 20, 20), "
            "tempfile.mkdtemp(), DEFAULT_TRIAL); assert r['status'] == 'done', r; "
            "print(sorted(m for m in ('scipy.stats', 'matplotlib') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         cwd=PKG.parent).stdout
    assert out.strip() == "[]"


def reachable(graph: dict[str, set[str]], starts, without=()) -> set[str]:
    """Every module that ``starts`` import, directly or not, not passing through ``without``."""
    seen, todo = set(), list(starts)
    while todo:
        for w in graph[todo.pop()] - seen - set(without):
            seen.add(w)
            todo.append(w)
    return seen


def test_experiment_and_analysis_do_not_import_each_other():
    """Data flow one way: world -> trial log -> summary -> analysis -> report. The runner
    writes trial logs and summaries and the analysis reads them, through the modules both
    import (fileio, run_folder, trial_log, summary_file, trial_summary); so neither package
    imports the other, and the runner reaches the analysis's per-trial measures only
    through trial_summary, which makes a summary of them."""
    graph = module_graph()
    experiment = {m for m in graph if m.startswith("hacob_mj.experiment")}
    analysis = {m for m in graph if m.startswith("hacob_mj.analysis")}
    assert experiment and analysis
    assert sorted(f"{a} -> {b}" for a in experiment | analysis for b in graph[a]
                  if {a, b} & experiment and {a, b} & analysis) == []
    assert reachable(graph, analysis) & experiment == set()
    assert "hacob_mj.trial_summary" in reachable(graph, experiment)                     # the bridge is seen
    assert reachable(graph, experiment, without={"hacob_mj.trial_summary"}) & analysis == set()


def test_a_cycle_is_found():
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


def test_the_graph_counts_the_packages_an_import_runs(tmp_path, monkeypatch):
    """``from p.q import x`` runs p and p.q's ``__init__``; a module's own packages began
    before it did; a name read from a package's ``__init__`` is an edge to it."""
    pkg = tmp_path / "p"
    (pkg / "q").mkdir(parents=True)
    for name, text in {"__init__.py": "from .a import A\n", "a.py": "from .q.b import B\nfrom . import c\nA = 1\n",
                       "c.py": "from . import A\n", "q/__init__.py": "", "q/b.py": "from .. import c\nB = 2\n",
                       "d.py": "import p.q.b\nimport importlib\nimportlib.import_module(f'p.q.{1}')\n"}.items():
        (pkg / name).write_text(text)
    monkeypatch.setattr(sys.modules[__name__], "PKG", pkg)
    graph = module_graph()
    assert graph == {"p": {"p.a"}, "p.a": {"p.q", "p.q.b", "p.c"}, "p.c": {"p"}, "p.q": set(),
                     "p.q.b": {"p.c"}, "p.d": {"p.q", "p.q.b"}}
    assert cycles(graph) == [["p", "p.a", "p.c", "p.q.b"]]   # c takes A from the __init__ that imports a


def test_every_test_dependency_is_used_by_a_test():
    """The test extra installs only what some test imports (``importorskip`` included), or
    the pytest plugin ``make test`` runs the tests with (pytest-xdist's ``-n``)."""
    import re
    import tomllib
    root = PKG.parent
    extra = tomllib.loads((root / "pyproject.toml").read_text())["project"]["optional-dependencies"]["test"]
    names = {re.match(r"[A-Za-z0-9_.-]+", req).group(0).lower().replace("-", "_") for req in extra}
    imported = set()
    for f in (root / "tests").glob("*.py"):
        for node in ast.walk(ast.parse(f.read_text())):
            if isinstance(node, ast.Import):
                imported |= {a.name.split(".")[0] for a in node.names}
            elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
                imported.add(node.module.split(".")[0])
            elif (isinstance(node, ast.Call) and getattr(node.func, "attr", None) == "importorskip"
                  and node.args and isinstance(node.args[0], ast.Constant)):
                imported.add(node.args[0].value.split(".")[0])
    makefile = (root / "Makefile").read_text()
    recipe = makefile[makefile.index("\ntest:"):].split("\n\n")[0]
    if re.search(r"pytest .*-n ", recipe):
        imported.add("pytest_xdist")
    assert names - imported == set()
