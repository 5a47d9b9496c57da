"""The side walls' friction of a 2D tank section (``add_rigid_body(side_wall_friction=kappa)``).

A disc of fluid turning as a rigid body inside a pinned circular tank, without gravity, viscosity
or artificial viscosity: the round wall pushes only along its normal, so the side walls' drag is
the one torque between fluid and tank. The fluid's rotation relative to the tank then decays as
exp(-kappa (1 + I_f / I_t) t) and the angular momentum of fluid and tank together stays what it
was (the tank takes the drag's reaction). Without the friction the tank stays at rest.
"""

import math

import numpy as np
import pytest

from warpsph.analysis.channel import side_wall_friction, side_wall_friction_rate
from warpsph.runtime.stepping import Stepper
from warpsph.scene import SceneBuilder

R, DX, OMEGA0 = 0.1, 0.01, 1.0


def disc_in_tank(kappa: float, inertia: float, share: float = 0.0):
    b = SceneBuilder(dim=2, dx=DX, gravity=0.0, c0=10.0, mu=0.0, alpha=0.0)
    b.add_fluid_box((-R, -R), (R, R), where=lambda p: np.hypot(p[:, 0], p[:, 1]) < R - 0.5 * DX)
    theta = np.linspace(0.0, 2.0 * math.pi, 65)
    circle = np.stack([R * np.cos(theta), R * np.sin(theta)], axis=1)
    b.add_rigid_body(name="tank", polylines=[circle], thickness=3 * DX, mass=1.0, inertia=inertia,
                     cog=(0.0, 0.0), pin=(0.0, 0.0), displace=False, side_wall_friction=kappa,
                     side_wall_inertia=share)
    return b.build()


def spinning_disc(kappa: float, inertia_ratio: float = 1.0, share: float = 0.0):
    """The scene (the fluid turning at OMEGA0 about the pin, the tank's inertia ``inertia_ratio`` times
    the fluid's, the side walls' share ``share`` of the flow's inertia) and the fluid's moment of inertia
    (kg m^2 per metre)."""
    probe = disc_in_tank(kappa, 1.0)
    i_fluid = float((probe.fluid_mass * (probe.fluid_x[:, :2] ** 2).sum(axis=1)).sum())
    scene = disc_in_tank(kappa, inertia_ratio * i_fluid, share)
    v = np.zeros_like(scene.fluid_x)
    v[:, 0], v[:, 1] = -OMEGA0 * scene.fluid_x[:, 1], OMEGA0 * scene.fluid_x[:, 0]
    return scene.replace(fluid_v=v), i_fluid


def spin(stepper):
    """(tank's rate, fluid's rotation rate relative to the tank, total angular momentum) now."""
    s = stepper.state
    n = stepper.solver.model.n_fluid
    x, v = s.x.numpy()[:n, :2], s.v.numpy()[:n, :2]
    m = stepper.solver.model.mass.numpy()[:n]
    w_tank = float(s.body_qd.numpy()[0][2])
    bodies = next(c for c in stepper.solver.components if type(c).__name__ == "RigidBodies")
    i_tank = float(bodies.inertia.numpy()[0])
    i_f = float((m * (x ** 2).sum(axis=1)).sum())
    l_f = float((m * (x[:, 0] * v[:, 1] - x[:, 1] * v[:, 0])).sum())
    return w_tank, l_f / i_f - w_tank, l_f + i_tank * w_tank


def test_the_rate_has_its_two_limits():
    nu, w = 1.0e-3, 3.0
    thin = side_wall_friction_rate(20.0, nu, w)  # a layer of 26 mm in 20 m: the next term is delta / b
    assert thin == pytest.approx(2.0 / 20.0 * math.sqrt(nu * w / 2.0), rel=0.003)
    thick = side_wall_friction_rate(0.002, nu, w)  # layer 26 mm in 2 mm: Hele-Shaw
    assert thick == pytest.approx(12.0 * nu / 0.002 ** 2, rel=1e-3)
    assert side_wall_friction(1e-5, nu, w).real == pytest.approx(12.0 * nu / 1e-10, rel=1e-6)


@pytest.mark.parametrize("inertia_ratio", [1.0, 3.0])
def test_the_tank_spins_up_and_angular_momentum_is_kept(inertia_ratio):
    kappa = 4.0
    scene, i_f = spinning_disc(kappa, inertia_ratio)
    st = Stepper(scene)
    w0, s0, l0 = spin(st)
    assert w0 == 0.0 and s0 == pytest.approx(OMEGA0, rel=1e-6)
    while st.t < 0.25:
        st.step(50)
    t = st.t
    w, s, l = spin(st)
    rate = kappa * (1.0 + 1.0 / inertia_ratio)
    assert s == pytest.approx(OMEGA0 * math.exp(-rate * t), rel=0.02)
    assert l == pytest.approx(l0, rel=2e-3)
    assert w == pytest.approx((OMEGA0 - s) / (1.0 + inertia_ratio), rel=0.02)


@pytest.mark.parametrize("share", [0.25, 1.0])
def test_the_walls_share_of_the_inertia_slows_the_spin_up_and_keeps_angular_momentum(share):
    # (1 + m_a) d(w_f - w_t)/dt = -kappa (w_f - w_t) - m_a ... for fluid and tank together: the relative spin
    # decays at kappa (1 + r) / (1 + m_a (1 + r)), r = I_f / I_t, and the two keep their angular momentum
    kappa, ratio = 4.0, 1.0
    scene, _ = spinning_disc(kappa, ratio, share)
    st = Stepper(scene)
    _, _, l0 = spin(st)
    while st.t < 0.25:
        st.step(50)
    w, s, l = spin(st)
    rate = kappa * (1.0 + 1.0 / ratio) / (1.0 + share * (1.0 + 1.0 / ratio))
    assert s == pytest.approx(OMEGA0 * math.exp(-rate * st.t), rel=0.02)
    assert l == pytest.approx(l0, rel=2e-3)
    assert w == pytest.approx((OMEGA0 - s) / (1.0 + ratio), rel=0.02)


def test_the_inertia_share_of_the_side_walls_needs_their_friction():
    b = SceneBuilder(dim=2, dx=DX)
    with pytest.raises(ValueError, match="side_wall_inertia"):
        b.add_rigid_body(name="t", polylines=[np.array([(0, 0), (1, 0), (1, 1), (0, 0)])], thickness=DX, mass=1.0,
                         inertia=1.0, cog=(0.5, 0.5), side_wall_inertia=0.2)


def test_without_it_the_round_tank_stays_at_rest():
    scene, _ = spinning_disc(0.0)
    st = Stepper(scene)
    while st.t < 0.25:
        st.step(50)
    w, s, _ = spin(st)
    assert abs(w) < 0.01 * OMEGA0 and s == pytest.approx(OMEGA0, rel=0.01)


def test_fluid_outside_the_tank_is_refused():
    b = SceneBuilder(dim=2, dx=DX, gravity=0.0, c0=10.0)
    b.add_fluid_box((0.0, 0.0), (0.5, 0.1))
    b.add_walls(box=((0.0, 0.0), (0.5, 0.3)))
    box = np.array([(0.1, 0.05), (0.2, 0.05), (0.2, 0.15), (0.1, 0.15), (0.1, 0.05)])
    b.add_rigid_body(name="hull", polylines=[box], thickness=2 * DX, mass=1.0, inertia=0.01, cog=(0.15, 0.1),
                     side_wall_friction=1.0)
    with pytest.raises(ValueError, match="must hold all of it"):
        Stepper(b.build())


@pytest.mark.parametrize("bad", [-1.0, math.nan, True])
def test_a_bad_rate_is_refused(bad):
    b = SceneBuilder(dim=2, dx=DX)
    with pytest.raises(ValueError, match="side_wall_friction"):
        b.add_rigid_body(name="t", polylines=[np.array([(0, 0), (1, 0), (1, 1), (0, 0)])], thickness=DX, mass=1.0,
                         inertia=1.0, cog=(0.5, 0.5), side_wall_friction=bad)


# -- a tank under a prescribed rotation (driven_rotation(..., side_wall_friction=kappa)) -------------------------

def turning_tank(kappa: float, rate: float, t_end: float = 0.3):
    """The fluid disc at rest inside the round wall group "tank" turned at ``rate`` (rad/s) from t = 0,
    without gravity or viscosity: the side walls' drag is the one torque on the fluid."""
    from warpsph.features.moving_walls.motion import record
    from warpsph.features.moving_walls.spec import driven_rotation

    b = SceneBuilder(dim=2, dx=DX, gravity=0.0, c0=10.0, mu=0.0, alpha=0.0)
    b.add_fluid_box((-R, -R), (R, R), where=lambda p: np.hypot(p[:, 0], p[:, 1]) < R - 0.5 * DX)
    theta = np.linspace(0.0, 2.0 * math.pi, 65)
    b.add_walls(polyline=np.stack([R * np.cos(theta), R * np.sin(theta)], axis=1), thickness=3 * DX, name="tank")
    t = np.linspace(0.0, t_end + 0.1, 200)
    b.add_component(driven_rotation("tank", record(t, rate * t, unit="rad"), pivot=(0.0, 0.0),
                                    side_wall_friction=kappa))
    return b.build()


def fluid_rotation(stepper):
    """(the fluid's rotation rate about the pivot, its moment of inertia) now."""
    s = stepper.state
    n = stepper.solver.model.n_fluid
    x, v = s.x.numpy()[:n, :2].astype(float), s.v.numpy()[:n, :2].astype(float)
    m = stepper.solver.model.mass.numpy()[:n]
    i_f = float((m * (x ** 2).sum(axis=1)).sum())
    return float((m * (x[:, 0] * v[:, 1] - x[:, 1] * v[:, 0])).sum()) / i_f, i_f


def test_a_turning_tank_spins_its_fluid_up_and_feels_the_reaction():
    kappa, rate = 4.0, 1.0
    st = Stepper(turning_tank(kappa, rate))
    while st.t < 0.25:
        st.step(50)
    t = st.t
    w, i_f = fluid_rotation(st)
    assert w == pytest.approx(rate * (1.0 - math.exp(-kappa * t)), rel=0.02)
    rot = next(c for c in st.solver.components if type(c).__name__ == "DrivenRotation")
    moment = rot.series(st.state)["tank.moment"]
    # the drag's reaction on the tank, -kappa I_f (rate - w); the round wall's pressure adds next to nothing
    assert moment == pytest.approx(-kappa * i_f * (rate - w), rel=0.03)


def test_without_it_a_turning_round_tank_leaves_its_fluid_at_rest():
    st = Stepper(turning_tank(0.0, 1.0))
    while st.t < 0.25:
        st.step(50)
    w, _ = fluid_rotation(st)
    assert abs(w) < 0.01


def test_a_turning_tank_that_does_not_hold_the_fluid_is_refused():
    from warpsph.features.moving_walls.motion import harmonic
    from warpsph.features.moving_walls.spec import driven_rotation

    b = SceneBuilder(dim=2, dx=DX, gravity=0.0, c0=10.0)
    b.add_fluid_box((0.0, 0.0), (0.5, 0.1))
    b.add_walls(box=((0.0, 0.0), (0.5, 0.3)))
    b.add_walls(polyline=np.array([(0.1, 0.15), (0.2, 0.15)]), thickness=2 * DX, name="flap")
    b.add_component(driven_rotation("flap", harmonic(0.1, omega=1.0, unit="rad"), pivot=(0.1, 0.15),
                                    side_wall_friction=1.0))
    with pytest.raises(ValueError, match="must hold all of it"):
        Stepper(b.build())


@pytest.mark.parametrize("bad", [-1.0, math.nan, True])
def test_a_bad_rate_of_a_rotation_is_refused(bad):
    from warpsph.features.moving_walls.motion import harmonic
    from warpsph.features.moving_walls.spec import driven_rotation

    with pytest.raises(ValueError, match="side_wall_friction"):
        driven_rotation("tank", harmonic(0.1, omega=1.0, unit="rad"), pivot=(0.0, 0.0), side_wall_friction=bad)
