"""Reports for toughness results files: matplotlib figures and an index.html, from HDF5 only; and the
results as pandas objects (load_summary, load_case; docs/results.md)."""

from .data import Results, load
from .series import compliance_figure, g_routes_figure
from .frames import Case, load_case, load_summary, summary_csv

__all__ = ["Results", "load", "g_routes_figure", "compliance_figure", "Case", "load_case", "load_summary",
           "summary_csv"]
