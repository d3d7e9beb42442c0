"""cohelm_analysis: offline analysis of cohelm trial runs.

Modules: io (read and validate a run folder), stats (the paper's paired MC/CC procedure),
metrics (what is compared and how trials pair), tlx (NASA-TLX weighted workload),
questionnaire (the post-trial questions on a text stream), plots (matplotlib figures),
report (stats.json, figures, report.md). CLIs: tools/analyze.py, tools/questionnaire.py.
"""

__version__ = "0.1.0"
