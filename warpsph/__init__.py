"""warpsph: weakly-compressible SPH of free-surface water and rigid bodies, as NVIDIA Warp kernels.

    import warpsph as ws
    scene = ws.scenes.dam_break(resolution=20)
    res = ws.run(scene, t_end=0.3, device="cpu")
    res.times, res.series["front"]
"""

from . import scenes
from .errors import SimulationError
from .run import Result, resume, run
from .scene import ComponentSpec, Scene, SceneBuilder

__version__ = "0.1.0"

__all__ = ["ComponentSpec", "Result", "Scene", "SceneBuilder", "SimulationError", "resume", "run", "scenes",
           "__version__"]


def __getattr__(name):
    # analysis, sweeps and io are imported on first use so that `import warpsph` stays light
    if name in ("analysis", "sweeps", "io", "references"):
        import importlib

        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module 'warpsph' has no attribute {name!r}")
