"""A floating box in the waves of a piston flume (warpsph.cases.waves and warpsph.features.rigid): its heave
and sway follow the waves with the amplitudes and phases of linear theory for a body small against the
wavelength.

The flume (CPU, coarse): 0.2 m of water at dx = 0.025 m (8 layers), T = 1.2 s (kh = 0.83, L = 1.52 m),
H = 0.04 m, c0 = 10 m/s, a damping zone over the last 1.2 m of 2.5 m. The box, 0.15 m wide (L / B = 10),
floats at its Archimedes draft d = 0.05 m (mass rho B d), free in sway and heave, its centre 0.9 m from the
paddle; a probe 0.35 m before it gives the wave that reaches it.

Expected, linear theory of a small body (eta = a cos(w t - k x)):
- sway: a floating body's mass is the displaced mass, so its horizontal motion is the water's, whatever
  its added mass: the particle excursion a cosh(k (z + h)) / sinh(k h), averaged over the draft, 1.383 a
  here, a quarter period behind the heave;
- heave: (rho B d + A33) z'' + rho g B z = rho g B a C + A33 a_z at the keel, C = cosh(k (h - d)) / cosh(k h),
  a_z = -w^2 a sinh(k (h - d)) / sinh(k h): z / a from 1.024 (A33 = 0) to 1.123 (A33 = rho B^2 / 2) over
  the range of added masses of a box at the surface; in phase with the surface above it.
"""

import math

import numpy as np
import pytest

import warpsph as ws
from warpsph.cases.floating.scene import box_outline
from warpsph.features.damping.spec import damping_zone
from warpsph.features.moving_walls.paddle import piston

DX, DEPTH, PERIOD, HEIGHT = 0.025, 0.2, 1.2, 0.04
WIDTH, BOX_HEIGHT, DRAFT = 0.15, 0.15, 0.05
X_BOX, X_PROBE = 0.9, 0.55
LENGTH, DAMPING = 2.5, 1.2
WINDOW = (2.2, 4.0)
"""The fit's window (s): after the ramp (one period) and the front's travel to the box, 1.5 periods."""


def box_in_flume():
    maker = piston(period=PERIOD, height=HEIGHT, ramp_time=PERIOD)
    wall_height = 2 * DEPTH
    b = ws.SceneBuilder(dim=2, dx=DX, c0=10.0)
    behind, _ = maker.reach(DEPTH, wall_height)
    back = behind + b.wall_layers * DX
    b.add_fluid_box((0.0, 0.0), (LENGTH, DEPTH), surface=DEPTH)
    b.add_walls(polyline=[(-back, 0.0), (LENGTH, 0.0), (LENGTH, wall_height)], side="right", name="flume")
    maker.add_to(b, depth=DEPTH, wall_height=wall_height, x=0.0, name="paddle")
    b.add_component(damping_zone(LENGTH - DAMPING, LENGTH, beta_max=10.0, name="beach"))
    b.add_elevation_probe("eta", X_PROBE)
    mass = b.rho0 * WIDTH * DRAFT
    bottom = DEPTH - DRAFT
    # a solid box (its walls half its width deep): free in sway and heave
    b.add_rigid_body(name="box", polylines=[box_outline(X_BOX, bottom, WIDTH, BOX_HEIGHT)], thickness=0.5 * WIDTH,
                     side="left", mass=mass, inertia=mass * (WIDTH**2 + BOX_HEIGHT**2) / 12.0,
                     cog=(X_BOX, bottom + 0.5 * BOX_HEIGHT), dofs=("x", "y"))
    return b.build(), maker.theory(DEPTH)


def harmonic(t, y, omega):
    """Amplitude, phase (y ~ A cos(omega t + phase)) and relative rms residual of a fit with a mean and a drift."""
    cols = np.stack([np.ones_like(t), np.cos(omega * t), np.sin(omega * t), t], axis=1)
    c, *_ = np.linalg.lstsq(cols, y, rcond=None)
    amplitude = math.hypot(c[1], c[2])
    residual = np.sqrt(np.mean((cols @ c - y) ** 2)) / amplitude
    return amplitude, math.atan2(-c[2], c[1]), residual


def expected_motion(wave, added_mass, g=9.81):
    """Sway / a and heave / a of linear theory for a small floating box (module docstring); ``added_mass``: A33 / rho (m^2)."""
    k, w, h, d, B = 2 * math.pi / wave.wavelength, 2 * math.pi / PERIOD, DEPTH, DRAFT, WIDTH
    sway = (math.sinh(k * h) - math.sinh(k * (h - d))) / (k * d * math.sinh(k * h))
    C, S = math.cosh(k * (h - d)) / math.cosh(k * h), math.sinh(k * (h - d)) / math.sinh(k * h)
    heave = (g * B * C - w**2 * added_mass * S) / (g * B - w**2 * (B * d + added_mass))
    return sway, heave


def wrapped(angle):
    return (angle + math.pi) % (2 * math.pi) - math.pi


def test_floating_box_sways_and_heaves_with_the_waves():
    scene, wave = box_in_flume()
    assert 8 < wave.wavelength / WIDTH < 12  # a long wave against the box
    res = ws.run(scene, t_end=WINDOW[1], output_dt=0.02)
    t, s = res.times, res.series
    window = (t >= WINDOW[0]) & (t <= WINDOW[1])
    omega = 2 * math.pi / PERIOD
    a, phase_eta, _ = harmonic(t[window], s["eta"][window], omega)
    heave, phase_heave, heave_residual = harmonic(t[window], s["box.y"][window], omega)
    sway, phase_sway, sway_residual = harmonic(t[window], s["box.x"][window], omega)
    # the wave arrived at about linear theory's amplitude (the coarse scheme takes 5 to 10 %)
    assert 0.8 * HEIGHT / 2 < a < 1.02 * HEIGHT / 2
    # both motions are oscillations at the wave's period (the fit leaves little)
    assert heave_residual < 0.25 and sway_residual < 0.25
    sway_expected, heave_low = expected_motion(wave, 0.0)
    _, heave_high = expected_motion(wave, 0.5 * WIDTH**2)
    assert sway_expected == pytest.approx(1.383, abs=1e-3) and heave_low < heave_high
    # measured 2026-12-16 (CPU): sway 1.285 a, heave 1.013 a; the surface loses some 3 % from the probe to
    # the box at this resolution. A locked, a twice too heavy, or an uncoupled box is far outside these bands
    assert 0.85 * sway_expected < sway / a < 1.1 * sway_expected
    assert 0.9 * heave_low < heave / a < 1.1 * heave_high
    # phases: the heave is the surface's 0.35 m on (k dx behind the probe), the sway a quarter period behind
    k = 2 * math.pi / wave.wavelength
    assert abs(wrapped(phase_heave - phase_eta + k * (X_BOX - X_PROBE))) < 0.35
    assert abs(wrapped(phase_sway - phase_heave + 0.5 * math.pi)) < 0.35
