"""Reports for toughness results files: matplotlib figures and an index.html, from HDF5 only; and the
results as pandas objects (load_summary, load_case; docs/results.md)."""

from .data import Results, load
from .figures import energy_release_rate_figure, compliance_figure
from .frames import Case, load_case, load_summary, summary_csv

__all__ = ["Results", "load", "energy_release_rate_figure", "compliance_figure", "Case", "load_case", "load_summary",
           "summary_csv"]
