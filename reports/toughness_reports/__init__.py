"""Reports for toughness results files: matplotlib figures and an index.html, from HDF5 only."""

from .data import Results, load
from .figures import energy_release_rate_figure, compliance_figure

__all__ = ["Results", "load", "energy_release_rate_figure", "compliance_figure"]
