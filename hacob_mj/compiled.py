"""Compiled kernels: plain Python functions, compiled ahead of time into one extension module.

The hot loops (the kinematic rules, the DMP rollout) are written once, as plain Python on
numpy arrays, and marked ``@kernel`` (helpers) or ``@kernel("signature")`` (called from
Python). ``kernels(module)`` gives a module's callable kernels: compiled ones from an
extension module that numba's ahead-of-time compiler (``numba.pycc``) built, or, where it
cannot be built, the plain functions themselves (the same numbers, slowly, with a
warning).

Why ahead of time: a process that imports numba to compile or load its cache holds
~160 MiB more (LLVM), whatever it runs; the extension needs numpy only. It is built once
per machine and source, in a separate process (so that process alone loads numba), into
``$HACOB_MJ_KERNELS_DIR`` (default ``~/.cache/hacob-mj/kernels``), under a name keyed by
the sources of ``MODULES``, the numba, numpy and Python versions and the processor: an
edited kernel is rebuilt, never run stale. Parallel processes wait on one build (a file
lock). The first build takes about 30 s (README, Speed).

The extension is compiled for the processor it runs on (its vector instructions: a
prototype of the late interest scoring's filter ran 2.4 times as fast with them as with
the generic x86-64 set, docs/speed.md), where that processor can be identified without loading LLVM (Linux's
``/proc/cpuinfo``); elsewhere for the generic one. A machine with another processor, a
cluster node sharing the cache folder, say, builds its own. Neither choice changes a
number: no kernel lets the compiler reorder floating-point sums, and the one allowed to
fuse a multiply and an add (``fastmath=``) only filters, with a margin, before an exact
choice.

``HACOB_MJ_KERNELS=python`` runs the plain functions (tests compare the two).
"""
from __future__ import annotations

import contextlib
import hashlib
import importlib
import importlib.machinery
import importlib.util
import os
import subprocess
import sys
import sysconfig
import warnings
from pathlib import Path
from types import SimpleNamespace

# the modules that define kernels, in build order
MODULES = ("hacob_mj.dmp", "hacob_mj.envs.kinematic", "hacob_mj.agent.nn_index", "hacob_mj.agent.prefix_knn",
           "hacob_mj.agent.grouped_index")
EXTENSION = "_hacob_mj_kernels"
_BUILDING = os.environ.get("HACOB_MJ_KERNELS_BUILD") == "1"
_EXPORTS: dict[str, list[tuple[str, str]]] = {}      # module -> [(function name, signature)]
_LOADED: dict[str, SimpleNamespace] = {}
_EXT = None
_WARNED = False


def kernel(arg=None, *, inline: bool = False, fastmath: frozenset = frozenset()):
    """Mark a kernel. ``@kernel``: a helper that kernels call; ``@kernel("void(f8[:], ...)")``:
    one that Python calls, with its numba signature (arrays of any layout: ``f8[:]``).
    ``@kernel(inline=True)``: a helper inlined into its callers, for a small one called in
    a hot loop (a call that passes arrays costs reference counting each time, more than
    such a helper's work); a loop that the compiler vectorises is better left a call.
    ``@kernel(fastmath={"contract", ...})``: a helper compiled with those of LLVM's
    floating-point freedoms (the exported functions take none: numba's ahead-of-time
    compiler has no such option), for a filter whose margin covers any rounding."""
    def mark(func, signature=None):
        if signature is not None:
            _EXPORTS.setdefault(func.__module__, []).append((func.__name__, signature))
        if _BUILDING:
            from numba import njit
            options = {"inline": "always"} if inline else {}
            if fastmath:
                options["fastmath"] = set(fastmath)
            return njit(**options)(func)
        return func
    if callable(arg):
        return mark(arg)
    return lambda func: mark(func, arg)


def _export_name(module: str, name: str) -> str:
    return f"{module.rsplit('.', 1)[-1]}__{name.lstrip('_')}"


def _key() -> str:
    """The extension's identity: its sources, and the versions it is compiled against."""
    h = hashlib.sha256()
    for module in MODULES:
        h.update(Path(importlib.util.find_spec(module).origin).read_bytes())
    h.update(Path(__file__).read_bytes())
    import numpy
    try:
        from importlib.metadata import version
        numba_version = version("numba")
    except Exception:                       # noqa: BLE001 - not installed: no build
        numba_version = "none"
    h.update(f"{numba_version} {numpy.__version__} {sys.version} {sysconfig.get_platform()}".encode())
    h.update(_processor().encode())
    return h.hexdigest()[:16]


def _processor() -> str:
    """This machine's processor and its instruction sets, from Linux's ``/proc/cpuinfo``
    (its model and flag lines), or "" where they cannot be read: then the extension is
    built for the generic instruction set of its platform."""
    try:
        lines = Path("/proc/cpuinfo").read_text().splitlines()
    except OSError:
        return ""
    keep = sorted({" ".join(line.split()) for line in lines
                   if line.startswith(("model name", "flags", "Features", "CPU implementer", "CPU part"))})
    return "\n".join(keep)


def target_cpu() -> str:
    """The processor the extension is compiled for: "host" (this one) where it can be
    identified, else "" (the platform's generic instruction set)."""
    return "host" if _processor() else ""


def _directory() -> Path:
    base = os.environ.get("HACOB_MJ_KERNELS_DIR")
    return Path(base) if base else Path.home() / ".cache" / "hacob-mj" / "kernels"


@contextlib.contextmanager
def _lock(path: Path):
    try:
        import fcntl
    except ImportError:                     # not POSIX: builds may race; each is atomic
        yield
        return
    with open(path, "a") as fh:
        fcntl.flock(fh.fileno(), fcntl.LOCK_EX)
        yield


def _suffix() -> str:
    return importlib.machinery.EXTENSION_SUFFIXES[0]


def extension_path() -> Path:
    """Where the extension of these sources is (or will be) built."""
    return _directory() / _key() / (EXTENSION + _suffix())


def _build(target: Path) -> None:
    """Build the extension at ``target`` in a fresh process (which alone loads numba)."""
    target.parent.mkdir(parents=True, exist_ok=True)
    with _lock(target.parent / ".lock"):
        if target.exists():
            return
        env = dict(os.environ, HACOB_MJ_KERNELS_BUILD="1")
        done = subprocess.run([sys.executable, "-m", "hacob_mj.compiled", str(target)], env=env,
                              capture_output=True, text=True)
        if done.returncode != 0 or not target.exists():
            raise RuntimeError(f"building the compiled kernels failed:\n{done.stdout[-2000:]}{done.stderr[-4000:]}")


def _extension():
    global _EXT
    if _EXT is None:
        path = extension_path()
        if not path.exists():
            _build(path)
        spec = importlib.util.spec_from_file_location(EXTENSION, path)
        ext = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(ext)
        _EXT = ext
    return _EXT


def kernels(module: str) -> SimpleNamespace:
    """The kernels ``module`` exports, by their function names: compiled, or the plain
    functions (``HACOB_MJ_KERNELS=python``, or when the build fails: with a warning)."""
    if module in _LOADED:
        return _LOADED[module]
    mod = sys.modules[module]
    names = [name for name, _ in _EXPORTS.get(module, [])]
    plain = SimpleNamespace(**{name: getattr(mod, name) for name in names})
    if os.environ.get("HACOB_MJ_KERNELS") == "python" or _BUILDING:
        _LOADED[module] = plain
        return plain
    try:
        ext = _extension()
        found = SimpleNamespace(**{name: getattr(ext, _export_name(module, name)) for name in names})
    except Exception as exc:                # noqa: BLE001 - any failure: the plain functions
        global _WARNED
        if not _WARNED:
            _WARNED = True
            lines = str(exc).strip().splitlines()
            warnings.warn(f"hacob-mj: compiled kernels unavailable, running plain Python (slow, the same "
                          f"numbers): {lines[0]} ... {' '.join(lines[-6:])}", RuntimeWarning, stacklevel=2)
        found = plain
    _LOADED[module] = found
    return found


def compiled_in_use(module: str) -> bool:
    """Whether ``module``'s kernels run compiled in this process."""
    ns = kernels(module)
    return any(getattr(ns, name) is not getattr(sys.modules[module], name)
               for name, _ in _EXPORTS.get(module, []))


def _main(target: str) -> None:
    """The build (run by ``_build`` with HACOB_MJ_KERNELS_BUILD=1): compile every exported
    kernel of ``MODULES`` into one extension at ``target``, written atomically."""
    import tempfile

    from numba.core.errors import NumbaPendingDeprecationWarning
    warnings.simplefilter("ignore", NumbaPendingDeprecationWarning)   # pycc: numba is pinned
    from numba.pycc import CC

    target_path = Path(target)
    with tempfile.TemporaryDirectory(dir=target_path.parent) as tmp:
        cc = CC(EXTENSION)
        cc.output_dir = tmp
        cc.verbose = False
        cc.target_cpu = target_cpu()
        for module in MODULES:
            mod = importlib.import_module(module)
            for name, signature in _EXPORTS.get(module, []):
                cc.export(_export_name(module, name), signature)(getattr(mod, name).py_func)
        cc.compile()
        built = next(Path(tmp).glob(EXTENSION + "*"))
        os.replace(built, target_path)


if __name__ == "__main__":
    from hacob_mj.compiled import _main as build   # the registry the kernel modules filled
    build(sys.argv[1])
