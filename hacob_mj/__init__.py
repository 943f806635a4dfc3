"""hacob-mj: HACOB (Forestier & Oudeyer, CogSci 2016) reproduced in MuJoCo."""
from .threads import THREAD_VARS  # noqa: F401  (re-exported)
from .version import __version__  # noqa: F401  (re-exported)


def __getattr__(name):
    # lazy: ``import hacob_mj`` stays cheap (no scipy, no simulator) until a trial is run
    if name == "run_trial":
        from .experiment.trial import run_trial
        return run_trial
    raise AttributeError(f"module 'hacob_mj' has no attribute {name!r}")
