"""Former name of `t2a.pipeline.html_report` (it writes ``report.html``).

Importing it gives that module itself, so patching a name here patches it there.
"""

import sys

from t2a.pipeline import html_report
from t2a.pipeline.html_report import data_uri, render_report, write_report

__all__ = ["data_uri", "render_report", "write_report"]

sys.modules[__name__] = html_report
