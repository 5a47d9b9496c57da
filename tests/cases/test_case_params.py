"""Each case records what it built as a typed dataclass (``scene.params``), and the ballast ship is a
typed :class:`ShipSpec` loaded from assets/ballast_ship.json (host side only: no run)."""

import dataclasses
import json
import math
import pickle

import pytest

import warpsph as ws
from warpsph.cases.ballast.analysis import hydrostatics, righting_lever
from warpsph.cases.ballast.scene import wave_flume
from warpsph.cases.ballast.ship import HullSpec, ShipSpec, reference_params, resolve_walls
from warpsph.cases.params import CaseParams
from warpsph.references import asset_path


def _scenes():
    box = dict(name="box", x=0.6, draft=0.08, width=0.24, height=0.2, mass=19.2)
    return {
        "hydrostatic": ws.scenes.hydrostatic_tank(0.04),
        "dam_break": ws.scenes.dam_break(resolution=8),
        "lobovsky": ws.scenes.dam_break(case="lobovsky", resolution=8),
        "sloshing": ws.scenes.sloshing_tank(4.0, dx=0.01),
        "floating": ws.scenes.boxes_in_tank(0.04, boxes=[box]),
        "ballast": ws.scenes.ballast_ship(case=3, H=0.5, dx=0.04, thicken_walls=True),
        "flume": wave_flume(0.05),
    }


@pytest.fixture(scope="module")
def scenes():
    return _scenes()


def test_every_case_records_a_frozen_dataclass_without_the_scene_s_own_numbers(scenes):
    for name, sc in scenes.items():
        prm = sc.params
        assert isinstance(prm, CaseParams) and dataclasses.is_dataclass(prm), name
        fields = {f.name for f in dataclasses.fields(prm)}
        # the particle spacing, dimension and density are the scene's own (scene.dx, scene.dim, scene.rho0)
        assert not fields & {"dx", "dim", "rho0", "g"}, name
        with pytest.raises(dataclasses.FrozenInstanceError):
            setattr(prm, next(iter(fields)), 0.0)
        # what the USD writer and a checkpoint do with it
        assert isinstance(dataclasses.asdict(prm), dict)
        assert pickle.loads(pickle.dumps(prm)) == prm, name


def test_case_params_hold_what_the_readers_need(scenes):
    sl = scenes["sloshing"].params
    assert sl.period == pytest.approx(2 * math.pi / sl.omega)
    assert sl.pivot == (sl.length / 2, -sl.axis_below)
    mm, lob = scenes["dam_break"].params, scenes["lobovsky"].params
    assert mm.H == 2 * mm.a and mm.time_scale == pytest.approx(math.sqrt(2 * 9.81 / mm.a))
    assert (lob.a, lob.H) == (0.6, 0.3) and lob.time_scale == pytest.approx(math.sqrt(9.81 / 0.3))
    hs = scenes["hydrostatic"].params
    assert hs.p_bottom_exact == pytest.approx(1000.0 * 9.81 * hs.depth) and hs.breadth is None
    box = scenes["floating"].params.boxes[0]
    assert box.draft_archimedes == pytest.approx(19.2 / (1000 * 0.24))
    ship = scenes["ballast"].params
    assert ship.case == 3 and ship.hydrostatics.GM == hydrostatics(3, 0.5, params=ship.ship).GM
    assert ship.masses.total == pytest.approx(ship.masses.hull + ship.masses.ballast)
    flume = scenes["flume"].params
    assert flume.tank == ShipSpec.load().tank and flume.probes == (2.0, 2.5, 3.0)


def test_old_dict_reads_still_work_with_a_warning(scenes):
    sc = scenes["dam_break"]
    with pytest.warns(DeprecationWarning, match=r"\.time_scale"):
        assert sc.params["time_scale"] == sc.params.time_scale
    with pytest.raises(KeyError, match="scene.dx"):
        sc.params["dx"]


def test_ship_spec_is_the_json_file():
    raw = json.loads(asset_path("ballast_ship.json").read_text())
    spec = ShipSpec.load()
    assert reference_params() == spec
    for section in ("tank", "flap", "hull", "ballast", "numerics"):
        values = {k: v for k, v in raw[section].items() if k != "notes"}
        assert dataclasses.asdict(getattr(spec, section)) == values
    assert spec.H_values == tuple(raw["H_values"])
    # a whole dict of the file (notes included) as overrides gives the same spec
    assert ShipSpec.load(raw) == spec


def test_ship_overrides_and_their_errors():
    spec = ShipSpec.load({"hull": {"mass": 300}, "flap": {"ramp_time": 0.5}})
    assert spec.hull.mass == 300.0 and isinstance(spec.hull.mass, float)
    assert spec.flap.ramp_time == 0.5 and spec.hull.inertia == ShipSpec.load().hull.inertia
    assert spec.merged({"hull": {"mass": 250.0}}).hull == ShipSpec.load().hull
    with pytest.raises(ValueError, match=r"'hull.weight' is not a parameter of the ballast ship .*'mass'"):
        ShipSpec.load({"hull": {"weight": 3}})
    with pytest.raises(ValueError, match="'hul' is not a parameter"):
        wave_flume(0.05, params={"hul": {"mass": 3}})
    with pytest.raises(ValueError, match="'hull' must be a dict"):
        ShipSpec.load({"hull": 300.0})
    with pytest.raises(ValueError, match="hull.mass='heavy' must be a finite number"):
        ShipSpec.load({"hull": {"mass": "heavy"}})
    with pytest.raises(ValueError, match="tanks_case3=2.5 must be a whole number"):
        ShipSpec.load({"ballast": {"tanks_case3": 2.5}})
    # a section may be given whole
    hull = dataclasses.replace(ShipSpec.load().hull, mass=280.0)
    assert ShipSpec.load({"hull": hull}).hull is hull
    assert isinstance(hull, HullSpec)


def test_analyses_take_the_spec_or_its_overrides():
    over = {"hull": {"mass": 280.0}, "ballast": {"water_depth": 0.12}}
    spec = ShipSpec.load(over)
    assert hydrostatics(2, 0.5, params=over) == hydrostatics(2, 0.5, params=spec)
    assert hydrostatics(2, 0.5, params=over).mass == pytest.approx(280.0 + 1000 * 1.02 * 0.12)
    assert (righting_lever(2, 0.5, [0.3], params=over) == righting_lever(2, 0.5, [0.3], params=spec)).all()
    a = ws.scenes.ballast_ship(case=2, H=0.5, dx=0.04, thicken_walls=True, params=over)
    b = ws.scenes.ballast_ship(case=2, H=0.5, dx=0.04, thicken_walls=True, params=spec)
    assert (a.fluid_x == b.fluid_x).all() and a.params == b.params
    assert a.params.ship.hull.mass == 280.0


def test_resolve_walls_returns_a_changed_copy():
    spec = ShipSpec.load()
    # dx = 0.01 m: the 0.04 m hull walls hold 4 layers (one-sided), the 0.02 m bulkheads 2 (two-sided)
    same, changed, sided = resolve_walls(spec, 0.01, 0.013)
    assert changed == {} and same == spec
    assert sided == {"hull.wall": False, "ballast.bulkhead_thickness": True}
    # dx = 0.02 m: the bulkheads would be one layer: thickened to the two-sided least, 2 layers
    thick, changed, sided = resolve_walls(spec, 0.02, 0.026)
    assert changed == {"ballast.bulkhead_thickness": (0.02, pytest.approx(0.04))}
    assert thick.ballast.bulkhead_thickness == pytest.approx(0.04) and thick.hull.wall == 0.04
    assert all(sided.values())
    assert spec.ballast.bulkhead_thickness == 0.02  # the given spec is left as it was
    # without the two-sided treatment every wall between two waters takes 4 layers
    one, changed, sided = resolve_walls(spec, 0.01, 0.013, two_sided=False)
    assert changed == {"ballast.bulkhead_thickness": (0.02, pytest.approx(0.04))} and not any(sided.values())
    scene = ws.scenes.ballast_ship(case=1, H=0.5, dx=0.05, thicken_walls=True)
    assert scene.params.thickened_walls["hull.wall"] == (0.04, pytest.approx(0.1))
    assert scene.params.ship.hull.wall == pytest.approx(0.1)
