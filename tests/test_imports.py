"""The package has no import cycles between its modules. Every edge counts: lazy imports
inside functions, imports under ``TYPE_CHECKING``, and imports of and by a package's
``__init__`` (importing a submodule runs its packages' ``__init__`` first)."""
import ast
from pathlib import Path

PKG = Path(__file__).resolve().parents[1] / "hacob_mj"


def module_graph() -> dict[str, set[str]]:
    files = {}
    for f in PKG.rglob("*.py"):
        parts = list(f.relative_to(PKG.parent).with_suffix("").parts)
        files[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = f
    graph = {}
    for name, f in files.items():
        package = name if f.name == "__init__.py" else name.rpartition(".")[0]
        targets = set()
        for node in ast.walk(ast.parse(f.read_text())):
            if isinstance(node, ast.Import):
                targets.update(a.name for a in node.names)
            elif isinstance(node, ast.ImportFrom):
                base = package.split(".")[: len(package.split(".")) - node.level + 1] if node.level else []
                target = ".".join(base + ([node.module] if node.module else []))
                targets.update(f"{target}.{a.name}" if f"{target}.{a.name}" in files else target for a in node.names)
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


def test_no_import_cycles():
    graph = module_graph()
    assert "hacob_mj.experiment.worker" in graph["hacob_mj.experiment.ray_executor"]   # the graph is read
    assert "hacob_mj.agent.strategies" in graph["hacob_mj.agent.architecture"]         # __init__ edges too
    assert "hacob_mj.experiment.trial" in graph["hacob_mj"]                             # and lazy ones
    assert cycles(graph) == []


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


def test_every_test_dependency_is_used_by_a_test():
    """The test extra installs only what some test imports (``importorskip`` included)."""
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
    assert names - imported == set()
