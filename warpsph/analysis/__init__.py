"""Time series to numbers: errors against references (dam break here; fits in sub-modules)."""

from .dam_break import FrontError, PeakComparison, front_error, lobovsky_first_peak

__all__ = ["FrontError", "PeakComparison", "front_error", "lobovsky_first_peak"]


def __getattr__(name):
    # feature analyses live in their own modules and load on first use
    import importlib

    for mod in ("sloshing", "ballast", "waves"):
        try:
            m = importlib.import_module(f".{mod}", __name__)
        except ModuleNotFoundError:
            continue
        if hasattr(m, name):
            return getattr(m, name)
    raise AttributeError(f"module 'warpsph.analysis' has no attribute {name!r}")
