"""warpsph: weakly-compressible SPH of free-surface water and rigid bodies, as NVIDIA Warp kernels.

    import warpsph as ws
    scene = ws.scenes.dam_break(resolution=20)
    res = ws.run(scene, t_end=0.3, device="cpu")
    res.times, res.series["front"]
    ws.run_resumable(scene, 0.3, checkpoint="ck/dam", checkpoint_dt=0.03)  # resumes if killed

The layers, from the bottom (docs/architecture.md): ``config``, ``errors``, ``references``,
``smoothing``; ``scene`` (what to simulate, NumPy); ``analysis`` (series to numbers); ``sim``
(Model, State, Solver, kernels); ``features`` (moving walls, rigid bodies, damping zones); ``io``;
``runtime`` (run, resume, checkpoints, batches); ``parallel`` (executors); ``cases`` (the paper's
and the validation's applications); and on top ``cli``, ``scenes`` and ``sweeps``.
"""

from . import features  # noqa: F401  (the feature packages register the components the scene declares)
from . import scenes
from .errors import SimulationError
from .runtime.result import Result
from .runtime.resumable import run_resumable
from .runtime.run import resume, run
from .scene import ComponentSpec, Scene, SceneBuilder
from .version import __version__

__all__ = ["ComponentSpec", "Result", "Scene", "SceneBuilder", "SimulationError", "resume", "run", "run_resumable",
           "scenes", "__version__"]


def __getattr__(name):
    # analysis, sweeps and io are imported on first use so that `import warpsph` stays light
    if name in ("analysis", "sweeps", "io", "references", "parallel"):
        import importlib

        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module 'warpsph' has no attribute {name!r}")
