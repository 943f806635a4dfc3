"""Old name of ``hacob_mj.trial_summary`` (``reduce`` is its ``summary_of``), kept only while
tests/test_dmp.py, edited elsewhere, still imports it: delete it then."""
from ..trial_summary import summary_of as reduce  # noqa: F401
from ..trial_summary import UnusableTrial, check_length, write_summary  # noqa: F401
