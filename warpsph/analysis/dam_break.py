"""Dam-break errors: surge front against Martin & Moyce / Koshizuka & Oka, impact pressure against Lobovsky."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import references


@dataclass
class FrontError:
    """Relative error of the surge front at the reference's sample times."""

    reference: str
    T: np.ndarray
    """Reference times T = t sqrt(2g/a)."""
    Z_ref: np.ndarray
    Z_sim: np.ndarray
    rel_error: np.ndarray
    """(Z_sim - Z_ref) / Z_ref at each T."""
    rms: float
    """Root mean square of ``rel_error``."""
    max_abs: float
    """Largest |rel_error|."""
    delay: float = 0.0
    """Start delay of the experiment (in T) that was allowed for: the simulation is compared at
    T - delay. 0 unless fitted (``fit_delay=True``)."""


def front_error(T, Z, *, reference: str = "martin_moyce", T_max: float = 2.5, fit_delay: bool = False,
                max_delay: float = 0.5) -> FrontError:
    """Compare a simulated front Z(T) (Z = x/a, T = t sqrt(2g/a)) with a published one up to ``T_max``.

    The simulated series is interpolated linearly at the reference's times; reference points later
    than the simulation are left out.

    ``fit_delay``: the experiments started their clocks when the gate began to lift, and the water
    needs a moment to get free of it, so measured fronts lag an instantaneous release. With this
    option the start delay (0 to ``max_delay``, in T) that minimises the RMS error is found, and
    the simulation at T - delay is compared with the reference at T. The delay is reported.
    """
    ref = {"martin_moyce": references.martin_moyce_front, "koshizuka_oka": references.koshizuka_oka_front}
    if reference not in ref:
        raise ValueError(f"reference={reference!r} must be one of {sorted(ref)}")
    data = ref[reference]()
    T = np.asarray(T, float)
    Z = np.asarray(Z, float)
    keep = (data["T"] <= T_max) & (data["T"] <= T.max()) & (data["T"] > 0)
    Tr, Zr = data["T"][keep], data["Z"][keep]

    def compare(delay):
        Zs = np.interp(Tr - delay, T, Z, left=Z[0])
        return Zs, (Zs - Zr) / Zr

    delay = 0.0
    if fit_delay:
        delays = np.linspace(0.0, max_delay, int(round(max_delay / 0.001)) + 1)
        rms = [np.sqrt(np.mean(compare(d)[1] ** 2)) for d in delays]
        delay = float(delays[int(np.argmin(rms))])
    Zs, rel = compare(delay)
    return FrontError(reference, Tr, Zr, Zs, rel, float(np.sqrt(np.mean(rel**2))), float(np.max(np.abs(rel))),
                      delay)


@dataclass
class PeakComparison:
    """First impact peak at Lobovsky's sensor 2, non-dimensional (t sqrt(g/H), p / (rho g H))."""

    t_sim: float
    p_sim: float
    p_median: float
    p_low: float
    """2.5 % percentile of the experiments' peak."""
    p_high: float
    """97.5 % percentile of the experiments' peak."""
    t_median: float
    inside_band: bool
    rel_error: float
    """(p_sim - p_median) / p_median."""


def lobovsky_first_peak(t_nd, p_nd, *, window: tuple[float, float] = (2.0, 3.5),
                        smooth: float = 0.0) -> PeakComparison:
    """Largest pressure in the first-impact window against the percentile band of Lobovsky et al.

    ``t_nd`` = t sqrt(g/H), ``p_nd`` = p / (rho g H). The experiments' peak band is the largest
    2.5 %, median and 97.5 % percentile curves within the same window.

    ``smooth`` (in t sqrt(g/H)): average the simulated signal over a centred window of that width
    first. A weakly compressible impact rings at the artificial sound speed: a water-hammer spike of
    about rho c0 u, then oscillations whose period scales with 1/c0 (about 0.05 at c0 = 10 v_max);
    averaged over that period the signal is the hydrodynamic pressure the sensors recorded.
    """
    ref = references.lobovsky_sensor2()
    t_nd = np.asarray(t_nd, float)
    p_nd = np.asarray(p_nd, float)
    if smooth > 0:
        step = np.median(np.diff(t_nd))
        k = max(1, int(round(smooth / step)))
        p_nd = np.convolve(p_nd, np.ones(k) / k, mode="same")
    ws = (t_nd >= window[0]) & (t_nd <= window[1])
    if not ws.any():
        raise ValueError(f"the simulation has no samples in the impact window t sqrt(g/H) in {window}")
    k = int(np.argmax(np.where(ws, p_nd, -np.inf)))
    wr = (ref["t_nd"] >= window[0]) & (ref["t_nd"] <= window[1])
    km = int(np.argmax(np.where(wr, ref["median"], -np.inf)))
    lo = float(ref["p2_5"][wr].max())
    hi = float(ref["p97_5"][wr].max())
    med = float(ref["median"][km])
    return PeakComparison(float(t_nd[k]), float(p_nd[k]), med, lo, hi, float(ref["t_nd"][km]),
                          bool(lo <= p_nd[k] <= hi), float((p_nd[k] - med) / med))
