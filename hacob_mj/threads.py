"""The thread-count variables of the BLAS / OpenMP libraries numpy may use.

A trial is sequential and parallelism is across trials, so each process wants one thread:
the CLI defaults them to 1 (before numpy loads), suite workers and Ray tasks are given 1.
"""
THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
               "BLIS_NUM_THREADS", "VECLIB_MAXIMUM_THREADS", "NUMEXPR_NUM_THREADS")
