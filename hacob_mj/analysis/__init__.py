"""The paper's measures, the overlapping-waves rule, statistics, figures and the report.

Data flow one way: trial file -> summary -> statistics and figures -> report. A summary is
made by hacob_mj/trial_summary.py from this package's per-trial measures (behaviour, abrupt
changes, exploration, tool choices, interests), and its file is hacob_mj/summary_file.py.
Trial logs, summaries and run folders are read through those modules, trial_log.py and
run_folder.py, never through ``hacob_mj.experiment``, which writes them. Every measure
reads the world's layout from its ``WorldSpec``, never from hard-coded indices. The report
is ``hacob_mj.analysis.report.analyze`` (not imported here: it loads matplotlib, and it
reads summaries, which trial_summary.py makes from this package: importing it here would
close a cycle).
"""
from .abrupt import abrupt_changes, trial_abrupt_changes
from .behaviour import CATEGORIES, behaviour, behaviour_curves, late_percentages
from .exploration import exploration, exploration_curves, grid_cells
from .stats import mann_whitney, stars
from .tools import interests_over_time, tool_choice_map
from .waves import criteria as waves_criteria
from .waves import overlapping_waves


__all__ = ["CATEGORIES", "abrupt_changes", "behaviour", "behaviour_curves", "exploration",
           "exploration_curves", "grid_cells", "interests_over_time", "late_percentages", "mann_whitney",
           "overlapping_waves", "stars", "tool_choice_map", "trial_abrupt_changes", "waves_criteria"]
