"""Writers and readers of run output (CSV here; USD needs the optional ``pxr``, imported on first use).

- :func:`read_usd` (``warpsph.io.read_usd``): a stage written by a run, back as NumPy arrays.
- :class:`UsdWriter` (``warpsph.io.UsdWriter``): the frame writer behind ``ws.run(..., usd=PATH)``.
"""


def read_usd(path, **kwargs):
    """Load a stage written by ``ws.run(..., usd=PATH)`` into NumPy arrays; see :func:`warpsph.io.usd.read_usd`."""
    from .usd import read_usd as _read_usd

    return _read_usd(path, **kwargs)


def __getattr__(name):
    if name in ("UsdWriter", "UsdRun", "UsdBody"):
        from . import usd

        return getattr(usd, name)
    raise AttributeError(f"module 'warpsph.io' has no attribute {name!r}")
