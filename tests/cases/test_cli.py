"""The command tree: one convention for every ``warpsph`` command (warpsph.cases.commands).

For every registered command: ``--help`` works and shows the common flags of its kind; a run at a
coarse, fast setting prints exactly one strict JSON document on stdout, its progress on stderr.
Then the refusals before a run (an end time too short for the command's analysis, silent
replacements, probes outside the walls) and the ``--help`` defaults.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys

import pytest

from warpsph.cases import commands
from warpsph.cli import EXIT_BAD_INPUT, main

# A coarse setting of each command, a few seconds on one CPU core; TMP is the test's folder.
FAST = {
    "hydrostatic": ["--dx", "0.04", "--t-end", "0.05", "--csv", "TMP/series.csv"],
    "dambreak": ["--resolution", "5", "--t-end", "0.05"],
    "slosh": ["--omega", "20", "--dx", "0.01", "--periods", "1", "--skip-periods", "0"],
    "slosh-sweep": ["--omega", "20", "--dx", "0.01", "--periods", "1", "--skip-periods", "0", "--csv", "TMP/sweep.csv"],
    "ballast": ["--case", "1", "--H", "0.4", "--dx", "0.04", "--thicken-walls", "--t-end", "0.05"],
    "ballast-sweep": ["--cases", "1", "--Hs", "0.4", "--dx", "0.04", "--thicken-walls", "--t-end", "0.05", "--out",
                      "TMP/ballast"],
    "ballast-hydrostatics": ["--Hs", "0.4", "--heel-step", "15", "--csv", "TMP/hydrostatics.csv"],
    "waves": ["--dx", "0.05", "--depth", "0.2", "--length", "2", "--period", "0.6", "--ramp-time", "0.3",
              "--probes", "0.3", "--t-end", "1.85"],
    "standing-wave": ["--dx", "0.05", "--depth", "0.2", "--period", "0.5", "--t-end", "0.5"],
    "waves-box": ["--experiment", "ren", "--dx", "0.05", "--time-shift", "1.6", "--t-end", "0.85"],
    "tuned-tank": ["--liquid", "water", "--dx", "0.03", "--t-end", "0.2"],
    "spheric10": ["--dx", "0.045", "--t-end", "2.8", "--output-dt", "0.01"],
}

PROGRESS = {"run": "t = ", "sweep": "[1/1]", "table": "| 0.4 | 1 |"}
"""What each kind of command shows on stderr while it works."""


def _strict(text: str):
    """json.loads refusing NaN and Infinity (not JSON), so that any parser reads the output."""
    def refuse(name):
        raise ValueError(f"{name} is not JSON")

    return json.loads(text, parse_constant=refuse)


def _cli(argv) -> int:
    try:
        return main(list(argv))
    except SystemExit as done:  # argparse's refusals and --help
        return done.code if isinstance(done.code, int) else 1


def _args(name, tmp_path):
    return [a.replace("TMP", str(tmp_path)) for a in FAST[name]]


def test_every_command_has_a_fast_setting():
    assert set(FAST) == set(commands.COMMANDS)
    assert set(commands.KINDS) == set(commands.COMMANDS)


@pytest.mark.parametrize("name", sorted(FAST))
def test_help_shows_the_common_flags(name, capsys):
    assert _cli([name, "--help"]) == 0
    text = capsys.readouterr().out  # help goes to stdout, where the user asked for it
    for flag in commands.COMMON_FLAGS[commands.KINDS[name]]:
        alternatives = flag if isinstance(flag, tuple) else (flag,)
        assert any(f"{f} " in text for f in alternatives), f"{name} --help lacks {alternatives}"
    assert "(default None)" not in text, f"{name} --help shows a default it derives as None"


@pytest.mark.parametrize("name", sorted(FAST))
def test_one_json_document_on_stdout_progress_on_stderr(name, tmp_path, capfd):
    rc = _cli([name] + _args(name, tmp_path))
    out, err = capfd.readouterr()
    assert rc == 0, err[-2000:]
    doc = _strict(out)  # the whole of stdout is one document
    assert isinstance(doc, dict) and doc
    assert PROGRESS[commands.KINDS[name]] in err, f"{name}: no progress on stderr:\n{err[-1000:]}"


def test_quiet_silences_the_progress(capfd):
    assert _cli(["hydrostatic"] + FAST["hydrostatic"][:4] + ["--quiet"]) == 0
    out, err = capfd.readouterr()
    _strict(out)
    assert "t = " not in err


def test_stdout_is_json_at_the_c_level_too(tmp_path):
    # Warp prints from C as well: only a separate process sees what reaches the real file descriptor
    proc = subprocess.run([sys.executable, "-m", "warpsph.cli", "hydrostatic", "--dx", "0.04", "--t-end", "0.02"],
                          capture_output=True, text=True, cwd=tmp_path, timeout=300)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert _strict(proc.stdout)["steps"] > 0


def test_non_finite_numbers_are_written_as_null(capsys):
    commands.emit({"a": float("nan"), "b": [1.0, float("inf")], "c": 2})
    assert _strict(capsys.readouterr().out) == {"a": None, "b": [1.0, None], "c": 2}


# -- refused before the run, saying what is needed ------------------------------------------------
REFUSED = {
    "spheric10 window": (["spheric10", "--t-end", "1"], "t_end >= 2.775"),
    "spheric10 record": (["spheric10", "--t-end", "9"], "record ends at t = 8.35 s"),
    "waves-box window": (["waves-box", "--experiment", "hadzic", "--t-end", "5"], "needs t_end >= 6.8"),
    "slosh fit span": (["slosh", "--omega", "4", "--t-end", "2"], "t_end >= 3.142"),
    "slosh periods": (["slosh", "--omega", "4", "--periods", "1.5"], "--periods 1.5"),
    "slosh-sweep periods": (["slosh-sweep", "--omega", "4", "--periods", "1.5"], "--periods 1.5"),
    "lobovsky window": (["dambreak", "--case", "lobovsky", "--t-end", "0.3"], "t_end >= 0.6121"),
    "waves window": (["waves", "--t-end", "1"], "needs t_end >= 7.008"),
    "standing-wave period": (["standing-wave", "--t-end", "0.5"], "needs t_end >= 1"),
    "ballast G above the deck": (["ballast", "--case", "2", "--H", "0.9"], "between the keel and the deck"),
    "hydrostatics G above the deck": (["ballast-hydrostatics", "--Hs", "0.9"], "between the keel and the deck"),
    "ballast-sweep G above the deck": (["ballast-sweep", "--Hs", "0.5,0.9"], "between the keel and the deck"),
    "resolution 0": (["dambreak", "--resolution", "0"], "must be 1 or more"),
    "dx 0": (["hydrostatic", "--dx", "0"], "dx=0.0 must be a positive particle spacing"),
    "usd of a sweep": (["slosh-sweep", "--usd", "TMP/s.usd"], "writes no USD stage"),
    "heel": (["ballast", "--case", "1", "--H", "0.4", "--heel-deg", "95"], "strictly between -90 and 90"),
}


@pytest.mark.parametrize("case", sorted(REFUSED))
def test_refused_before_the_run(case, tmp_path, capfd):
    argv, message = REFUSED[case]
    csv = tmp_path / "series.csv"
    argv = [a.replace("TMP", str(tmp_path)) for a in argv] + ["--csv", str(csv)]
    assert _cli(argv) == EXIT_BAD_INPUT
    out, err = capfd.readouterr()
    assert message in err, err[-2000:]
    assert out == ""
    assert not csv.exists()  # nothing ran


def test_help_defaults_say_what_is_derived(capsys):
    def help_of(name):
        assert _cli([name, "--help"]) == 0
        return " ".join(capsys.readouterr().out.split())

    assert "2 pi / (40 omega)" in help_of("slosh")
    assert "default 0.02" in help_of("ballast")
    assert "/ --resolution" in help_of("dambreak")
    text = help_of("hydrostatic")
    for phrase in ("water depth H in m (default 0.2)", "tank length in m (default 0.4)", "2: a vertical section"):
        assert phrase in text


# -- probes outside the walls, refused at build ---------------------------------------------------
def _tank():
    from warpsph.scene import SceneBuilder

    b = SceneBuilder(dim=2, dx=0.05)
    b.add_fluid_box((0.0, 0.0), (0.5, 0.3))
    b.add_walls(box=((0.0, 0.0), (1.0, 0.6)), name="tank")
    return b


@pytest.mark.parametrize("add, message", [
    (lambda b: b.add_pressure_probe("p", (1.2, 0.1)), "pressure probe 'p'"),
    (lambda b: b.add_elevation_probe("eta", -0.5), "elevation probe 'eta'"),
    (lambda b: b.add_extent_probe("front", axis=0, lo=(2.0, 0.0), hi=(3.0, 1.0)), "extent probe 'front'"),
])
def test_probe_outside_every_wall_box_is_refused(add, message):
    b = _tank()
    add(b)
    with pytest.raises(ValueError, match=message):
        b.build()


def test_probes_inside_or_on_a_wet_face_are_kept():
    b = _tank()
    b.add_pressure_probe("sensor", (1.0, 0.015))  # on the wall, as Lobovsky's sensor 2
    b.add_elevation_probe("eta", 0.9)  # dry at the start: NaN, not refused
    scene = b.build()
    assert set(scene.pressure_probes) == {"sensor"} and set(scene.elevation_probes) == {"eta"}


def test_polyline_walls_bound_the_probes_by_their_extent():
    from warpsph.scene import SceneBuilder

    b = SceneBuilder(dim=2, dx=0.05)
    b.add_fluid_box((0.0, 0.0), (1.0, 0.3))
    b.add_walls(polyline=[(0.0, 0.6), (0.0, 0.0), (1.0, 0.0), (1.0, 0.6)], side="right")
    b.add_elevation_probe("far", 5.0)
    with pytest.raises(ValueError, match="the extent of the walls"):
        b.build()


def test_the_readme_commands_are_commands():
    # every `warpsph NAME` of the README's code lines names a registered command
    readme = open(os.path.join(os.path.dirname(__file__), "..", "..", "README.md")).read()
    names = set(re.findall(r"(?m)(?:^    |&& )warpsph ([a-z][a-z0-9-]*)", readme))
    assert names and names <= set(commands.COMMANDS), names - set(commands.COMMANDS)
