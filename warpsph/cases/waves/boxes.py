"""Floating boxes in wave flumes (issue 14 item 3): two experiments with measured motions.

- :func:`ren2015_box_flume`: Ren, He, Dong and Wen (2015), ``assets/data/floating_box_ren2015``: a
  piston making regular waves (H = 0.10 m, T = 1.2 s, Madsen's second order, no ramp) in 0.40 m of
  water, a box 0.30 m x 0.20 m of relative density 0.5 at 1.8 m from the piston's rest face, a plane
  beach (1.8 m over 7 m) from 4.8 m. Record: surge (with its drift), heave, roll over 1.9..9.0 s.
- :func:`hadzic_box_flume`: Hadzic, Hennig, Peric and Xing-Kaeding (2005),
  ``assets/data/floating_box_hadzic2005``: the flap flume of
  :func:`warpsph.cases.waves.experiments.hadzic_flume` (the measured chirp, its sign
  :data:`~warpsph.cases.waves.experiments.HADZIC_SIGN`) with the box 0.10 m x 0.05 m of relative
  density 0.68 between x = 2.06 and 2.16 m. Record: heave, sway, roll over 6.3..8.1 s, and the
  elevation at N1 (1.16 m) and N2 (2.66 m).

Frames and conventions (SI, radians; what the comparison assumes is in :func:`compare`):
x along the flume from the paddle's rest face (Ren's experiment frame has that face at x = 0.2 m:
:attr:`BoxInWavesParams.x_offset`), z (the scene's y) up from the flat bed; time from the start of
the paddle's motion; the box's series are those of a primary rigid body
(:mod:`warpsph.features.rigid`): ``sway`` = x_G - x_G(0) (the experiments' surge or sway), ``heave``
= z_G - z_G(0), ``roll`` counter-clockwise positive seen with x to the right and z up (rad).

Each box is a uniform solid: mass rho_r rho0 B H per metre, G at its centre, inertia
m (B^2 + H^2) / 12 about G, floating at the Archimedes draft m / (rho0 B) from the start. The scenes
default to the scheme the waves study proposes (``docs/validation/waves.md``: Wendland C2,
h = 2 dx, alpha = 0); any physics keyword overrides it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...analysis.harmonics import fit_harmonics
from ...analysis.hydrostatics import (archimedes_draft, box_metacentric_height, dry_heave_period,
                                      dry_roll_period)
from ...features.damping.spec import damping_zone
from ...features.moving_walls.paddle import WaveMaker
from ...references import data_path
from ...scene import Scene, SceneBuilder
from ..params import CaseParams
from .scheme import WAVE_SCHEME, wave_physics  # noqa: F401 (WAVE_SCHEME: named in the docstrings)
from .experiments import HADZIC_SIGN, _bed_flume, hadzic_flap


EXPERIMENTS = ("ren", "hadzic")
"""The experiments' short names (:func:`measured_motions`, :func:`compare`)."""


@dataclass(frozen=True)
class BoxInWavesParams(CaseParams):
    """What :func:`ren2015_box_flume` / :func:`hadzic_box_flume` built (``scene.params``); SI units."""

    experiment: str
    """"ren" or "hadzic"."""
    maker: str
    """"piston" or "flap"."""
    depth: float
    """Still-water depth over the flat bed (m)."""
    x_offset: float
    """The experiment's x of the paddle's rest face (m): x_experiment = x + x_offset."""
    gauges: dict
    """{gauge name: x (m from the paddle's rest face)}; the series are ``eta_X`` (height above the bed)."""
    period: float
    """Regular waves: T (s); NaN for a record."""
    wave_height: float
    """Regular waves: H (m) of the wave maker's theory; NaN for a record."""
    record_end: float
    """The paddle record's last time (s); inf for regular waves."""
    box_width: float
    """B (m)."""
    box_height: float
    """D (m)."""
    relative_density: float
    """The box's mean density over rho0."""
    mass: float
    """m (kg per metre)."""
    inertia: float
    """About G (kg m^2 per metre): a uniform box, m (B^2 + D^2) / 12."""
    kg: float
    """G above the keel (m): D / 2."""
    draft: float
    """The Archimedes draft m / (rho0 B) (m), the one it starts at."""
    cog0: tuple
    """G at the start (x, z) (m)."""
    gm: float
    """Metacentric height upright: T/2 + B^2 / (12 T) - KG (m)."""
    heave_period_dry: float
    """2 pi sqrt(m / (rho0 g B)) (s): the heave period without added mass (a lower bound)."""
    roll_period_dry: float
    """2 pi sqrt(I / (m g GM)) (s): the roll period without added inertia (a lower bound)."""


def box_constants(width: float, height: float, relative_density: float, *, rho0: float = 1000.0,
                  g: float = 9.81) -> dict:
    """Mass, inertia, draft, KG, GM and the dry natural periods of a uniform box (per metre)."""
    for key, val in (("width", width), ("height", height), ("relative_density", relative_density)):
        if not (isinstance(val, (int, float)) and math.isfinite(val) and val > 0):
            raise ValueError(f"{key}={val!r} must be positive")
    if relative_density >= 1.0:
        raise ValueError(f"relative_density={relative_density} must be below 1: the box must float")
    mass = relative_density * rho0 * width * height
    inertia = mass * (width**2 + height**2) / 12.0
    draft = archimedes_draft(mass, width, rho0)
    kg = 0.5 * height
    gm = box_metacentric_height(width, draft, kg)
    return dict(mass=mass, inertia=inertia, draft=draft, kg=kg, gm=gm,
                heave_period_dry=dry_heave_period(mass, width, rho0=rho0, g=g),
                roll_period_dry=dry_roll_period(inertia, mass, gm, g=g))


def add_box(builder, *, x: float, depth: float, width: float, height: float, relative_density: float,
            heave0: float = 0.0, name: str = "box") -> dict:
    """A uniform box upright at its Archimedes draft in water ``depth`` (m) deep (raised by ``heave0``,
    m: released from there it heaves), centred on ``x`` (m), free in sway, heave and roll, the scene's
    primary body; returns :func:`box_constants` with ``cog``, G at the start."""
    c = box_constants(width, height, relative_density, rho0=builder.rho0, g=builder.g)
    if not (math.isfinite(heave0) and abs(heave0) < min(c["draft"], height - c["draft"])):
        raise ValueError(f"heave0={heave0!r} m must keep the box afloat and its deck dry: |heave0| < "
                         f"{min(c['draft'], height - c['draft']):.3g} m")
    keel = depth - c["draft"] + heave0
    x0, x1 = x - 0.5 * width, x + 0.5 * width
    outline = [(x0, keel), (x1, keel), (x1, keel + height), (x0, keel + height), (x0, keel)]
    # rows at (k + 1/2) dx inside each face; where the box is thinner than the wall layers it is
    # filled solid (the rows of opposite faces meet in the middle, their duplicates removed)
    layers = min(builder.wall_layers, math.ceil(0.5 * min(width, height) / builder.dx - 1e-9))
    thickness = layers * builder.dx
    if min(width, height) < builder.dx:
        raise ValueError(f"the box ({width:g} m x {height:g} m) is thinner than a particle spacing "
                         f"dx={builder.dx:g} m: use a smaller dx")
    cog = (float(x), keel + c["kg"])
    builder.add_rigid_body(name=name, polylines=[outline], thickness=thickness, side="left", mass=c["mass"],
                           inertia=c["inertia"], cog=cog, primary=True)
    return dict(c, cog=cog)


def _physics(physics: dict) -> dict:
    return wave_physics(physics)


def ren2015_box_flume(dx: float = 0.02, *, ramp_time: float = 0.0, second_order: bool = True, box: bool = True,
                      **physics) -> Scene:
    """Ren et al. (2015): the piston flume and box of the module docstring.

    ``ramp_time`` (s): the piston's smooth start (0 as in the experiment's set-up); ``second_order``:
    Madsen's paddle correction (on, as there). The beach is cut at z = 0.7 m (0.3 m above the still
    water; the waves' run-up stays below). Gauges ``eta_1`` and ``eta_3`` (1.0 m and 3.0 m from the
    piston, ahead of and behind the box) show the waves made. ``box=False``: the same flume without
    the box, with one more gauge, ``GB``, where the box's centre would be (1.8 m): the waves the box
    meets (``scene.params`` still describes the box, which is not there). ``physics``: as for
    :class:`warpsph.SceneBuilder`, over :data:`WAVE_SCHEME`.
    """
    depth, x_offset = 0.40, 0.2
    if not (isinstance(dx, (int, float)) and math.isfinite(dx) and 0 < dx <= 0.05):
        raise ValueError(f"dx={dx!r} must lie in (0, 0.05] m: the box's draft of 0.10 m needs two particle layers")
    maker = WaveMaker("piston", period=1.2, height=0.10, ramp_time=ramp_time, second_order=second_order)
    top = 0.7
    bed = [(5.0 - x_offset, 0.0), (5.0 - x_offset + top * 7.0 / 1.8, top)]
    box_x = 2.0 - x_offset
    gauges = {"G1": 1.0, "G3": 3.0} if box else {"G1": 1.0, "GB": box_x, "G3": 3.0}
    box_constants_at_start = {}

    def with_box(b):
        if box:
            box_constants_at_start.update(add_box(b, x=box_x, depth=depth, width=0.30, height=0.20,
                                                  relative_density=0.5))
        else:  # what the box would be, for the params; no body
            c = box_constants(0.30, 0.20, 0.5, rho0=b.rho0, g=b.g)
            box_constants_at_start.update(c, cog=(box_x, depth - c["draft"] + c["kg"]))

    scene, motion = _bed_flume(dx, maker, depth=depth, bed=bed, wall_height=0.8, gauges=gauges,
                               name="ren2015_box" if box else "ren2015_flume", before_build=with_box,
                               **_physics(physics))
    wave = maker.theory(depth, g=float(scene.physics.gravity))
    return scene.replace(params=_params("ren", "piston", depth, x_offset, gauges, wave.period, wave.height,
                                        motion.end, 0.30, 0.20, 0.5, box_constants_at_start))


def hadzic_box_flume(dx: float = 0.01, *, record_scale: float = HADZIC_SIGN, **physics) -> Scene:
    """Hadzic et al. (2005): the flap flume (the measured chirp, degrees relative to its first value
    times ``record_scale``) and the box of the module docstring. ``physics``: as for
    :class:`warpsph.SceneBuilder`, over :data:`WAVE_SCHEME`."""
    if not (isinstance(dx, (int, float)) and math.isfinite(dx) and 0 < dx <= 0.025):
        raise ValueError(f"dx={dx!r} must lie in (0, 0.025] m: the box is 0.05 m high and floats 0.034 m deep")
    maker = hadzic_flap(record_scale)
    depth = 0.40
    gauges = {"N1": 1.16, "N2": 2.66}
    box = {}

    def with_box(b):
        box.update(add_box(b, x=2.11, depth=depth, width=0.10, height=0.05, relative_density=0.68))

    scene, motion = _bed_flume(dx, maker, depth=depth, bed=[(4.0, 0.0), (10.0, 0.6)], wall_height=0.8,
                               gauges=gauges, name="hadzic2005_box", before_build=with_box, **_physics(physics))
    nan = float("nan")
    return scene.replace(params=_params("hadzic", "flap", depth, 0.0, gauges, nan, nan, motion.end, 0.10, 0.05,
                                        0.68, box))


BOXES = {"ren": dict(width=0.30, height=0.20, relative_density=0.5),
         "hadzic": dict(width=0.10, height=0.05, relative_density=0.68)}
"""The two experiments' boxes (m, and the density over rho0)."""


def box_in_still_water(dx: float = 0.025, *, box: str = "ren", heave0: float = 0.02, depth: float = 0.40,
                       tank_length: float = 3.0, damping_length: float = 1.0, **physics) -> Scene:
    """One of the experiments' boxes (``box``: a key of :data:`BOXES`) released ``heave0`` (m) above its
    Archimedes draft in the middle of a tank of still water ``depth`` deep and ``tank_length`` long,
    with a damping zone ``damping_length`` long at each end (so that the waves it radiates do not come
    back): its free heave, for the natural period against hydrostatics. ``physics``: as for
    :class:`warpsph.SceneBuilder`, over :data:`WAVE_SCHEME`."""
    if box not in BOXES:
        raise ValueError(f"box={box!r} must be one of {sorted(BOXES)}")
    if not (0 < damping_length and 2 * damping_length + 2 * BOXES[box]["width"] < tank_length):
        raise ValueError(f"damping_length={damping_length} m: two zones and the box must fit in tank_length="
                         f"{tank_length} m")
    if physics.get("c0") is None and physics.get("v_max") is None:
        physics["v_max"] = math.sqrt(float(physics.get("gravity", 9.81)) * depth)  # as the flumes: c0 = 10 sqrt(g h)
    b = SceneBuilder(dim=2, dx=dx, **_physics(physics))
    b.add_fluid_box((0.0, 0.0), (tank_length, depth))
    b.add_walls(box=((0.0, 0.0), (tank_length, 2.0 * depth)), name="tank")
    b.add_component(damping_zone(damping_length, 0.0, name="left"))
    b.add_component(damping_zone(tank_length - damping_length, tank_length, name="right"))
    c = add_box(b, x=0.5 * tank_length, depth=depth, heave0=heave0, **BOXES[box])
    b.name = f"{box}_box_still_water"
    nan = float("nan")
    return b.build().replace(params=_params(box, "none", depth, 0.0, {}, nan, nan, math.inf,
                                            BOXES[box]["width"], BOXES[box]["height"],
                                            BOXES[box]["relative_density"], c))


def _params(experiment, maker, depth, x_offset, gauges, period, wave_height, record_end, width, height, rel,
            box) -> BoxInWavesParams:
    return BoxInWavesParams(
        experiment=experiment, maker=maker, depth=depth, x_offset=x_offset, gauges=gauges, period=period,
        wave_height=wave_height, record_end=record_end, box_width=width, box_height=height, relative_density=rel,
        mass=box["mass"], inertia=box["inertia"], kg=box["kg"], draft=box["draft"], cog0=box["cog"], gm=box["gm"],
        heave_period_dry=box["heave_period_dry"], roll_period_dry=box["roll_period_dry"])


# -- the records --------------------------------------------------------------------------------

def measured_motions(experiment: str) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """{name: (times s, values)} of an experiment's measured records, as the files give them in SI
    (roll in rad, its sign as in the file): "ren": surge, heave (m), roll; "hadzic": heave, sway (m),
    roll, and the elevations N1, N2 (m)."""
    if experiment == "ren":
        a = np.loadtxt(data_path("floating_box_ren2015", "motions.csv"), delimiter=",", skiprows=1)
        return {"surge": (a[:, 0], a[:, 1]), "heave": (a[:, 0], a[:, 2]), "roll": (a[:, 0], np.radians(a[:, 3]))}
    if experiment == "hadzic":
        with open(data_path("floating_box_hadzic2005", "measured.txt"), encoding="latin-1") as fh:
            rows = [line.rstrip("\n").split("\t") for line in fh.readlines()[2:]]
        out = {}
        for name, c, scale in (("N1", 0, 1.0), ("N2", 2, 1.0), ("heave", 4, 1.0), ("roll", 6, math.pi / 180.0),
                               ("sway", 8, 1.0)):
            pairs = np.array([(float(r[c]), float(r[c + 1])) for r in rows
                              if len(r) > c + 1 and r[c].strip() and r[c + 1].strip()])
            order = np.argsort(pairs[:, 0], kind="stable")
            out[name] = (pairs[order, 0], pairs[order, 1] * scale)
        return out
    raise ValueError(f"experiment={experiment!r} must be one of {EXPERIMENTS}")


# -- the comparison -----------------------------------------------------------------------------

def harmonic_fit(t, y, period: float, *, harmonics: int = 2) -> dict:
    """Least squares y = c + d (t - t_mid) + sum_n a_n cos(n w t - phi_n) over the samples (t, y).

    Returns ``mean`` c (at the middle time), ``drift_rate`` d (unit/s), ``amplitude`` a_1 and
    ``phase`` phi_1 (rad: a later signal has a larger phase), ``amplitude2`` a_2, ``rms_residual``.
    """
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    ok = np.isfinite(t) & np.isfinite(y)
    t, y = t[ok], y[ok]
    if len(t) < 2 * harmonics + 3:
        raise ValueError(f"{len(t)} samples are too few for a fit of {harmonics} harmonics and a trend")
    w = 2.0 * math.pi / period
    fit = fit_harmonics(t, y, [n * w for n in range(1, harmonics + 1)], trend_about=0.5 * (t[0] + t[-1]))
    return dict(mean=fit.mean, drift_rate=fit.trend, amplitude=fit.amplitude(0), phase=fit.phase(0),
                rms_residual=fit.rms_residual, amplitude2=fit.amplitude(1) if harmonics >= 2 else 0.0)


def _wrap(angle: float) -> float:
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def _best_lag(grid, sim_t, sim_y, meas_y, max_lag):
    lags = np.arange(-max_lag, max_lag + 1e-9, 0.005)
    scores = [float(np.dot(np.interp(grid + s, sim_t, sim_y), meas_y)) for s in lags]
    return float(lags[int(np.argmax(scores))])


def compare(times, series, params: BoxInWavesParams, *, window: tuple[float, float] | None = None,
            roll_sign: float | None = None, time_shift: float = 0.0, max_lag: float = 0.3) -> list[dict]:
    """The simulated motions against the measured ones over ``window`` (s; default the records' own:
    Ren 1.91..8.98 s, Hadzic 6.3..8.1 s, cut at the run's end).

    Conventions assumed: the records' times are the run's times plus ``time_shift`` (s; Ren: a later
    DualSPHysics release shifts its record by -0.1 s); surge/sway and heave are displacements of G
    (the Ren surge record starts at -0.10 m, a datum the file does not explain: each record's mean is
    taken off before the rms error, the means are reported); ``roll_sign``: the factor turning the
    record's roll into counter-clockwise positive (default :data:`ROLL_SIGN` of the experiment).

    Per motion: ``rms_ratio`` (simulated over measured rms about the mean), ``lag`` (s, positive: the
    simulation late, the cross-correlation's peak within ``max_lag``), ``error`` (rms of the
    difference over the measured rms, means taken off, unshifted), ``mean_sim``, ``mean_measured``.
    Ren (regular waves), from :func:`harmonic_fit`: ``amplitude_sim`` / ``amplitude_measured`` (the
    first harmonic), ``amplitude_ratio``, ``phase_deg`` (simulated minus measured, positive: late),
    ``drift_rate_sim`` / ``drift_rate_measured`` (m/s) and ``drift_sim`` / ``drift_measured`` (m over
    the window). Hadzic: ``range_ratio`` (peak to peak) and the gauges N1, N2 the same way.
    """
    roll_sign = ROLL_SIGN[params.experiment] if roll_sign is None else float(roll_sign)
    if roll_sign not in (1.0, -1.0):
        raise ValueError(f"roll_sign={roll_sign} must be +1 or -1")
    t_sim = np.asarray(times, float)
    records = measured_motions(params.experiment)
    default = (1.91, 8.98) if params.experiment == "ren" else (6.3, 8.1)
    t0, t1 = window or default
    t1 = min(t1, float(t_sim[-1]) + time_shift)
    if t1 - t0 < 0.5:
        raise ValueError(f"the window {t0:g}..{t1:g} s holds less than 0.5 s of the run (t_end {t_sim[-1]:g} s): "
                         "run longer")
    sim = {"surge": series["sway"], "sway": series["sway"], "heave": series["heave"], "roll": series["roll"]}
    for name, x in params.gauges.items():
        sim[name] = np.asarray(series[f"eta_{x:g}"], float) - params.depth
    rows = []
    for name, (tm, ym) in records.items():
        ym = ym * (roll_sign if name == "roll" else 1.0)
        m = (tm >= t0) & (tm <= t1)
        if m.sum() < 8:
            continue
        lo, hi = max(t0, tm[m][0]), min(t1, tm[m][-1])
        grid = np.arange(lo, hi, 0.005)
        ts = t_sim + time_shift  # the simulated series on the record's clock
        ys = np.asarray(sim[name], float)
        e_meas = np.interp(grid, tm, ym)
        e_sim = np.interp(grid, ts, ys)
        row = dict(motion=name, window=(float(lo), float(hi)), mean_sim=float(e_sim.mean()),
                   mean_measured=float(e_meas.mean()), rms_measured=float(np.std(e_meas)),
                   rms_ratio=float(np.std(e_sim) / np.std(e_meas)),
                   range_ratio=float(np.ptp(e_sim) / np.ptp(e_meas)),
                   error=float(np.sqrt(np.mean(((e_sim - e_sim.mean()) - (e_meas - e_meas.mean())) ** 2))
                               / np.std(e_meas)),
                   lag=_best_lag(grid, ts, ys - e_sim.mean(), e_meas - e_meas.mean(), max_lag),
                   correlation=float(np.corrcoef(e_sim, e_meas)[0, 1]))
        if params.experiment == "ren":
            fs = harmonic_fit(grid, e_sim, params.period)
            fm = harmonic_fit(grid, e_meas, params.period)
            row.update(amplitude_sim=fs["amplitude"], amplitude_measured=fm["amplitude"],
                       amplitude_ratio=fs["amplitude"] / fm["amplitude"],
                       phase_deg=math.degrees(_wrap(fs["phase"] - fm["phase"])),
                       drift_rate_sim=fs["drift_rate"], drift_rate_measured=fm["drift_rate"],
                       drift_sim=fs["drift_rate"] * (hi - lo), drift_measured=fm["drift_rate"] * (hi - lo))
        rows.append(row)
    return rows


ROLL_SIGN = {"ren": 1.0, "hadzic": 1.0}
"""The factor turning each record's roll into counter-clockwise positive, as assumed by default
(see ``docs/validation/experiments.md (boxes in waves)`` for the evidence; the READMEs leave it open)."""
