"""Old name of ``hacob_mj.summary_file`` (and of the summary paths, now run_folder.py), kept
only while tests/test_dmp.py, edited elsewhere, still imports it: delete it then."""
from ..run_folder import SUMMARY_SUFFIX as SUFFIX  # noqa: F401
from ..run_folder import is_summary, summary_path, trial_path  # noqa: F401
from ..summary_file import (ARRAYS, DTYPES, FORMAT, FORMAT_VERSION, IDENTITY, Summary,  # noqa: F401
                            identity, load, save, up_to_date)
