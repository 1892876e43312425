"""Reports: self-contained folders with index.html, PNG plots and JSON — the rating of a twin
test against a test (:mod:`.rating_report`, rating.json) and the biofidelity of the twin against a
volunteer family (:mod:`.biofidelity_report`, biofidelity.json; imported on its own).

Reusable pieces: :mod:`thor_twin.report.plots` (figures and axes helpers) and
:mod:`thor_twin.report.html` (page, tables, images).
"""
from .rating_report import rating_report_dict, write_rating_report

__all__ = ["rating_report_dict", "write_rating_report"]
