"""hacob-mj: HACOB (Forestier & Oudeyer, CogSci 2016) reproduced in MuJoCo."""
__version__ = "0.1.0"

# The thread-count variables of the BLAS / OpenMP libraries numpy may use. A trial is
# sequential and parallelism is across trials, so each process wants one thread: the CLI
# defaults them to 1 (before numpy loads), suite workers and Ray tasks are given 1.
THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
               "BLIS_NUM_THREADS", "VECLIB_MAXIMUM_THREADS", "NUMEXPR_NUM_THREADS")


def __getattr__(name):
    # lazy: ``import hacob_mj`` stays cheap (no scipy, no simulator) until a trial is run
    if name == "run_trial":
        from .experiment.trial import run_trial
        return run_trial
    raise AttributeError(f"module 'hacob_mj' has no attribute {name!r}")
