"""Errors a run raises."""


class SimulationError(RuntimeError):
    """A run went unstable or broke a health check. The output written so far stays valid.

    Attributes: ``time`` (s), ``step``, ``what`` (a short tag), ``where`` (particle, position or
    body, when known), ``fix`` (the likely remedy) and ``result`` (the partial result, when one
    exists).
    """

    def __init__(self, message: str, *, time: float | None = None, step: int | None = None,
                 what: str = "", where: str = "", fix: str = "", result=None):
        super().__init__(message)
        self.time = time
        self.step = step
        self.what = what
        self.where = where
        self.fix = fix
        self.result = result
