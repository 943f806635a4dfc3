"""Old name of ``hacob_mj.trial_log``, kept only while tests/test_dmp.py, edited elsewhere,
still imports it: delete it then."""
from ..fileio import open_npz  # noqa: F401
from ..run_folder import timing_path  # noqa: F401
from ..trial_log import (ARRAYS, TrialLog, is_complete, load, read_meta, read_timing, save,  # noqa: F401
                         save_timing)
