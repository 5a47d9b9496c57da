"""Running a scene: :func:`run` in small pieces (:mod:`.schedule` the event times, :mod:`.launcher`
the blocks of steps and CUDA graphs, :mod:`.recorder` the output-time series, :mod:`.writers` the
frames, :mod:`.progress`, :mod:`.result`), :func:`resume` from a :mod:`.checkpoint`,
:func:`run_resumable` (resume a run cut short, or start it, with checkpoints: :mod:`.resumable`), the
:class:`Result`, and batched runs (:mod:`.batch`)."""

from .result import Result
from .resumable import run_resumable
from .run import resume, run

__all__ = ["Result", "resume", "run", "run_resumable"]
