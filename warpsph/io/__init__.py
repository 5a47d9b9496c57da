"""Writers and readers of run output (CSV here; USD needs the optional ``pxr``)."""
