"""Wind and the cross-range axis: tables, profiles, validation, and the 3D runs against scipy."""

import dataclasses
import json
import math
import re

import numpy as np
import pytest

from paratrooper import REPORT_JUMP, ParameterError, simulate
from paratrooper.cli.main import main
from paratrooper.physics.wind import (
    SMOOTHING,
    PowerProfile,
    UniformWind,
    WindTable,
    components,
    read_wind_table,
    wind_at,
)

from .reference import reference_jump, wind

# The wind contract: touchdown point within 1 cm and touchdown time within 0.01 s of scipy.
T_TOL, X_TOL = 0.01, 0.01
#: Fill times agree as the deploy speeds do: 1 mm/s in about 50 m/s.
FILL_RTOL = 1e-4
VECTOR = dataclasses.replace(REPORT_JUMP, duration=math.inf, drag_law="vector", name="vector")
#: The whole jump (canopy from physics, ISA, pull at 1500 m, Knacke fill), which wind now blows on.
WHOLE = dataclasses.replace(
    VECTOR,
    deploy_time=None,
    deploy_altitude=1500.0,
    drag_freefall=None,
    freefall_drag_area=0.5,
    drag_open=None,
    canopy_diameter=7.0,
    canopy_cd=0.56,
    atmosphere="isa",
    fill_time="auto",
    name="whole",
)
TABLE = WindTable((0.0, 300.0, 1000.0, 2000.0, 5000.0), (2.0, 6.0, 8.0, -3.0, 10.0), (1.0, 4.0, -2.0, 5.0, 12.0))


def write(path, text):
    path.write_text(text)
    return path


# --- tables and conventions -------------------------------------------------------------


def test_components_follow_the_meteorological_convention():
    # from dead ahead: a head wind; from the left of the track: toward +z (right)
    wx, wz = components([10.0, 10.0, 10.0], [90.0, 0.0, 180.0], heading=90.0)
    np.testing.assert_allclose(wx, [-10.0, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(wz, [0.0, 10.0, -10.0], atol=1e-12)


def test_sounding_and_component_tables_agree(tmp_path):
    a = write(tmp_path / "a.csv", "# a sounding\naltitude,speed,direction,temperature\n0,5,270,15\n\n5000,12,300,-18\n")
    table = read_wind_table(a, heading=0.0)
    assert table.altitude == (0.0, 5000.0)
    np.testing.assert_allclose(table.wind_x, [0.0, -12 * math.cos(math.radians(300))], atol=1e-12)
    np.testing.assert_allclose(table.wind_z, [5.0, -12 * math.sin(math.radians(300))], atol=1e-12)
    b = write(tmp_path / "b.csv", "wind_z,altitude,wind_x\n5,0,0\n1,5000,2\n")
    assert read_wind_table(b).wind_x == (0.0, 2.0)


def test_wind_at_is_the_linear_interpolation_of_the_table():
    jump = dataclasses.replace(WHOLE, wind_table=TABLE)
    h = np.linspace(-100.0, 5200.0, 5301)
    wx, wz = wind_at(jump, h)
    # the smooth corners move the wind by at most SMOOTHING/2 times the slope change there
    bound = SMOOTHING / 2 * np.max(np.abs(np.diff(np.diff(TABLE.wind_x) / np.diff(TABLE.altitude))))
    assert bound < 1e-6
    np.testing.assert_allclose(wx, np.interp(h, TABLE.altitude, TABLE.wind_x), atol=bound + 1e-12)
    np.testing.assert_allclose(wz, np.interp(h, TABLE.altitude, TABLE.wind_z), atol=1e-5)


@pytest.mark.parametrize("profile", ["power", "log"])
def test_profiles_match_their_formulas(profile):
    jump = dataclasses.replace(WHOLE, wind_x=4.0, wind_z=-2.0, wind_profile=profile, ground_elevation=100.0)
    for h in (0.0, 0.5, 10.0, 55.0, 800.0):
        wx, wz = wind_at(jump, 100.0 + h)
        ex, ez = wind(jump, 100.0 + h)
        assert wx == pytest.approx(ex, abs=1e-5)
        assert wz == pytest.approx(ez, abs=1e-5)
    assert float(wind_at(jump, 110.0)[0]) == pytest.approx(4.0, abs=1e-9)  # the reference height


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("altitude,wind_x\n0,1\n5000,2\n", "header must name"),
        # a file's line is its line in the file (the header is line 1); a row is the table's own
        ("altitude,wind_x,wind_z\n0,1,2\n5000,fast,2\n", "line 3 of .*'fast' is not a number"),
        ("altitude,wind_x,wind_z\n0,1,2\n3000,1,2\n2000,1,2\n", r"2000 m \(row 3 of the table\) is not increasing"),
        ("altitude,wind_x,wind_z\n0,1,2\n0,1,2\n5000,1,2\n", r"0 m \(row 2 of the table\) is duplicated"),
        ("altitude,wind_x,wind_z\n0,1,2\n", r"^wind_table: needs at least two rows in '.*w\.csv'$"),
        ("altitude,wind_x,wind_z\n0,1,2\n5000,1\n", "line 3 of .* has 2 cells"),
        # decimal commas: 0, 2.5, 1.0 written 0,2,5,1,0 was read as 0, 2, 5 without a word
        ("altitude,wind_x,wind_z\n0,2,5,1,0\n5000,1,2\n", "line 2 of .* has 5 cells, expected 3 as its header"),
        ("altitude,wind_x,wind_z\n0,1,2\n2500,1,2,3\n5000,1,2\n", "line 3 of .* has 4 cells, expected 3"),
        ("altitude,wind_x,wind_z\n0,nan,2\n5000,1,2\n", "line 2 of .*must be finite"),
        # a quote left open ends with its line: it joined the next lines, and the rows parted from the lines
        ('altitude,wind_x,wind_z\n0,1,2\n"5000\n",1,2\n6000,1,2\n', "line 3 of .* has 1 cells"),
        ("", "is empty"),
    ],
)
def test_bad_tables(tmp_path, text, message):
    with pytest.raises(ParameterError, match=message) as info:
        read_wind_table(write(tmp_path / "w.csv", text))
    assert info.value.parameter == "wind_table"


def test_a_header_of_thousands_of_characters_is_shown_cut(tmp_path, monkeypatch):
    # before: the message showed the whole 5000-character header (the fuzz test's bound is 500)
    monkeypatch.chdir(tmp_path)
    write(tmp_path / "w.csv", "a" * 5000 + "\naltitude,wind_x,wind_z\n0,1,2\n5000,1,2\n")
    with pytest.raises(ParameterError, match=r"^wind_table: 'w\.csv' has columns a{117}\.\.\.; its header") as info:
        read_wind_table("w.csv")
    assert len(str(info.value)) < 300


def test_heading_is_needed_for_a_sounding_and_refused_for_components(tmp_path):
    sounding = write(tmp_path / "s.csv", "altitude,speed,direction\n0,5,270\n5000,8,280\n")
    with pytest.raises(ParameterError, match="heading"):
        read_wind_table(sounding)
    with pytest.raises(ParameterError, match="<= 360"):
        read_wind_table(sounding, heading=400.0)
    with pytest.raises(ParameterError, match="heading"):
        read_wind_table(write(tmp_path / "c.csv", "altitude,wind_x,wind_z\n0,1,2\n5000,1,2\n"), heading=10.0)
    with pytest.raises(ParameterError, match="direction in .* must be from 0 to 360 .*line 2 of the file has 370"):
        read_wind_table(write(tmp_path / "d.csv", "altitude,speed,direction\n0,5,370\n5000,8,280\n"), heading=0.0)


@pytest.mark.parametrize("where", ["option", "scenario"])
def test_a_heading_that_places_the_jump_on_the_map_leaves_a_component_table_as_it_is(tmp_path, where):
    from paratrooper.cli.main import build_parser
    from paratrooper.cli.options import jump_from_args

    table = write(tmp_path / "c.csv", "altitude,wind_x,wind_z\n0,2,1\n6000,4,0\n")
    write(tmp_path / "c.toml", 'wind_table = "c.csv"\ndrag_law = "vector"\n')
    given = (
        ["--wind-table", str(table), "--drag-law", "vector"]
        if where == "option"
        else ["--scenario", str(tmp_path / "c.toml")]
    )
    with pytest.raises(ParameterError, match="^heading: applies to a speed,direction wind table"):
        jump_from_args(build_parser().parse_args(["simulate", *given, "--heading", "30"]))
    jump = jump_from_args(build_parser().parse_args(["simulate", *given, "--exit", "45", "7", "--heading", "30"]))
    assert jump.flat["wind_table"].altitude == (0.0, 6000.0)
    assert jump.flat["wind_table"].wind_x == (2.0, 4.0)
    assert jump.flat["wind_table"].wind_z == (1.0, 0.0)


@pytest.mark.parametrize(
    ("rows", "speed"),
    [
        # 200 m/s toward the track's side would be a wind_z of 200, but the user wrote a speed
        ("# a comment\n0,5,270\n5000,200,270\n", "200"),
        ("0,5,270\n# a comment\n5000,-1,270\n", "-1"),
    ],
)
def test_a_soundings_speed_outside_its_range_is_refused_by_its_line(tmp_path, rows, speed):
    path = write(tmp_path / "s.csv", "altitude,speed,direction\n" + rows)
    with pytest.raises(ParameterError) as info:
        read_wind_table(path, heading=0.0)
    assert info.value.parameter == "wind_table"
    assert info.value.message == f"speed in {str(path)!r} must be from 0 to 150 [m/s]; line 4 of the file has {speed}"


@pytest.mark.parametrize(
    ("changes", "parameter"),
    [
        (dict(drag_law="component", wind_x=3.0), "drag_law"),
        (dict(wind_table=TABLE, wind_x=1.0), "wind_table"),
        (dict(wind_table=TABLE, wind_profile="log"), "wind_table"),
        (dict(wind_table=dataclasses.replace(TABLE, altitude=(260.0, 300.0, 1000.0, 2000.0, 5000.0))), "wind_table"),
        (dict(wind_table=dataclasses.replace(TABLE, altitude=(0.0, 300.0, 1000.0, 2000.0, 4000.0))), "wind_table"),
        (dict(wind_reference_height=-10.0), "wind_reference_height"),
        (dict(wind_roughness=20.0), "wind_roughness"),
        (dict(wind_exponent=1.5), "wind_exponent"),
        (dict(wind_profile="cubic"), "wind_profile"),
        (dict(wind_x=math.nan), "wind_x"),
    ],
)
def test_bad_wind_parameters(changes, parameter):
    with pytest.raises(ParameterError) as info:
        dataclasses.replace(WHOLE, **changes)
    assert info.value.parameter == parameter


def test_report_fidelity_refuses_wind():
    with pytest.raises(ParameterError, match="report"):
        dataclasses.replace(WHOLE, numerics=dataclasses.replace(WHOLE.numerics, fidelity="report"), wind_x=1.0)


# --- runs against the independent integrator ---------------------------------------------


@pytest.mark.parametrize(
    "changes",
    [
        # a constant atmosphere where ISA adds nothing to the wind check (and ambiance makes scipy slow)
        dict(wind_x=3.0, wind_z=-4.0, atmosphere="constant"),
        pytest.param(dict(wind_x=3.0, wind_z=5.0, wind_profile="power", atmosphere="constant"), marks=pytest.mark.slow),
        pytest.param(
            dict(wind_x=-3.0, wind_z=5.0, wind_profile="log", ground_elevation=250.0, atmosphere="constant"),
            marks=pytest.mark.slow,
        ),
        pytest.param(dict(wind_table=TABLE), marks=pytest.mark.slow),
    ],
    ids=["uniform", "power", "log", "table-isa"],
)
def test_touchdown_against_scipy(changes):
    jump = dataclasses.replace(WHOLE, **changes)
    r = simulate(jump)
    ref = reference_jump(jump)
    t, s = ref["landing"]
    assert r.deploy.t == pytest.approx(ref["deploy"][0], abs=T_TOL)
    assert r.opening.fill_time == pytest.approx(ref["fill_time"], rel=FILL_RTOL)
    assert r.landing.t == pytest.approx(t, abs=T_TOL)
    assert r.landing.x == pytest.approx(s[0], abs=X_TOL)
    assert r.landing.z == pytest.approx(s[2], abs=X_TOL)
    assert r.landing.drift == pytest.approx(math.hypot(s[0], s[2]), abs=X_TOL)
    # the jumper really drifted: the wind moved the landing point by much more than the tolerance
    assert abs(r.landing.z) > 100.0


#: A static-line-like jump into a strong head wind: the canopy deploys 3 s after exit, while the
#: jumper still moves forward through the air much faster than over the ground.
HEAD_WIND = dataclasses.replace(
    WHOLE, altitude=1000.0, deploy_altitude=None, deploy_time=3.0, wind_x=-20.0, atmosphere="constant"
)


def test_fill_time_is_knackes_at_the_airspeed_in_a_head_wind():
    r = simulate(HEAD_WIND)
    ref = reference_jump(HEAD_WIND)
    _, s = ref["deploy"]
    airspeed = math.hypot(s[3] + 20.0, s[4])
    ground_speed = math.hypot(s[3], s[4])
    # the case tells the two apart: the fill times they give differ by far more than the tolerance
    assert airspeed / ground_speed > 1.2
    assert ref["fill_time"] == pytest.approx(8.0 * 7.0 / airspeed, rel=1e-12)
    assert r.opening.fill_time == pytest.approx(ref["fill_time"], rel=FILL_RTOL)
    t, land = ref["landing"]
    assert r.landing.t == pytest.approx(t, abs=T_TOL)
    assert r.landing.x == pytest.approx(land[0], abs=X_TOL)
    assert r.opening.peak_force == pytest.approx(ref["peak_force"], rel=5e-3)


def test_drift_rate_under_canopy_equals_the_wind():
    r = simulate(dataclasses.replace(WHOLE, wind_x=3.0, wind_z=-4.0))
    assert r.landing.vx == pytest.approx(3.0, abs=1e-6)
    assert r.landing.vz == pytest.approx(-4.0, abs=1e-6)


@pytest.mark.slow
def test_reversing_the_cross_wind_mirrors_the_landing():
    mirrored = dataclasses.replace(TABLE, wind_z=tuple(-w for w in TABLE.wind_z))
    a = simulate(dataclasses.replace(WHOLE, wind_table=TABLE))
    b = simulate(dataclasses.replace(WHOLE, wind_table=mirrored))
    assert b.landing.z == pytest.approx(-a.landing.z, abs=1e-6)
    assert b.landing.x == pytest.approx(a.landing.x, abs=1e-6)
    assert b.landing.t == pytest.approx(a.landing.t, abs=1e-9)


@pytest.mark.slow
def test_a_rotated_wind_rotates_the_landing():
    # With no aircraft speed the vector law has no preferred horizontal axis, so
    # the 3D model under a wind at 30 degrees must be the 2D model's answer rotated.
    still = dataclasses.replace(WHOLE, aircraft_speed=0.0)
    plane = simulate(dataclasses.replace(still, wind_x=5.0))
    assert plane.z.tolist() == [0.0] * plane.z.size
    angle = math.radians(30.0)
    turned = simulate(dataclasses.replace(still, wind_x=5.0 * math.cos(angle), wind_z=5.0 * math.sin(angle)))
    assert turned.landing.x == pytest.approx(plane.landing.x * math.cos(angle), abs=1e-4)
    assert turned.landing.z == pytest.approx(plane.landing.x * math.sin(angle), abs=1e-4)
    assert turned.landing.t == pytest.approx(plane.landing.t, abs=1e-6)


def test_no_cross_wind_keeps_the_2d_model():
    from paratrooper import build_model

    along = dataclasses.replace(WHOLE, wind_x=4.0)
    with build_model(along, np.linspace(0.0, 1.0, 3), phase="freefall") as model:
        assert model.z is None
        assert model.vz is None
    r = simulate(along)
    assert not r.z.any()
    assert not r.vz.any()
    assert r.landing.z == 0.0


# --- the command line -------------------------------------------------------------------


@pytest.mark.slow
def test_cli_wind_table_run(tmp_path, capsys):
    table = write(tmp_path / "w.csv", "altitude,speed,direction\n0,5,270\n1000,8,280\n5000,15,300\n")
    args = ["--drag-law", "vector", "--duration", "ground", "--wind-table", str(table), "--heading", "0"]
    out = [str(tmp_path / n) for n in ("o.json", "o.csv", "figs")]
    assert main([*args, "--json", out[0], "--csv", out[1], "--figures", out[2]]) == 0
    text = capsys.readouterr().out
    assert "z [m]" in text
    assert "right of track" in text
    data = json.loads((tmp_path / "o.json").read_text())
    assert data["landing"]["z"] > 500.0
    assert data["parameters"]["wind_table"]["source"] == str(table)
    header = (tmp_path / "o.csv").read_text().splitlines()[0].split(",")
    assert {"z", "vz"} <= set(header)
    names = {p.name for p in (tmp_path / "figs").iterdir()}
    assert {"ground_track.png", "trajectory_3d.png", "drift.png"} <= names


GOOD = "altitude,wind_x,wind_z\n0,1,2\n6000,3,4\n"
CLI_BAD = [
    (["--wind-table", "missing.csv"], "--wind-table", "does not exist"),
    (["--wind-table", "cols.csv"], "--wind-table", "header must name"),
    (["--wind-table", "text.csv"], "--wind-table", "is not a number"),
    (["--wind-table", "unsorted.csv"], "--wind-table", "not increasing"),
    (["--wind-table", "high.csv"], "--wind-table", "must span the ground"),
    (["--wind-table", "good.csv", "--wind-x", "2"], "--wind-table", "not both"),
    (["--wind-x", "2", "--wind-profile", "log", "--wind-reference-height", "-5"], "--wind-reference-height", "> 0"),
    (["--heading", "30"], "--heading", "--wind-table"),
    (["--wind-table", "sounding.csv"], "--heading", "is needed"),
]


@pytest.mark.parametrize(("args", "option", "message"), CLI_BAD, ids=[" ".join(a) for a, _, _ in CLI_BAD])
def test_cli_bad_wind_input(tmp_path, monkeypatch, capsys, args, option, message):
    monkeypatch.chdir(tmp_path)
    write(tmp_path / "good.csv", GOOD)
    write(tmp_path / "cols.csv", "altitude,wind\n0,1\n6000,2\n")
    write(tmp_path / "text.csv", "altitude,wind_x,wind_z\n0,1,calm\n6000,3,4\n")
    write(tmp_path / "unsorted.csv", "altitude,wind_x,wind_z\n0,1,2\n6000,3,4\n3000,1,1\n")
    write(tmp_path / "high.csv", "altitude,wind_x,wind_z\n300,1,2\n6000,3,4\n")
    write(tmp_path / "sounding.csv", "altitude,speed,direction\n0,5,270\n6000,8,280\n")
    before = sorted(p.name for p in tmp_path.iterdir())
    status = main(["--drag-law", "vector", *args, "--json", "o.json", "--csv", "o.csv", "--figures", "figs"])
    err = capsys.readouterr().err.strip().splitlines()
    assert status == 2
    assert len(err) == 1, err
    assert err[0].startswith(f"paratrooper: error: {option}:"), err
    assert message in err[0], err
    assert sorted(p.name for p in tmp_path.iterdir()) == before


def test_cli_component_law_with_wind_is_refused(capsys, tmp_path):
    assert main(["--wind-x", "3", "--json", str(tmp_path / "o.json")]) == 2
    err = capsys.readouterr().err
    assert "--drag-law" in err
    assert "vector" in err
    assert not (tmp_path / "o.json").exists()


# --- scenario files ---------------------------------------------------------------------


def test_scenario_reads_a_sounding_beside_it(tmp_path):
    from paratrooper.scenario.file import load_jump, write_jump

    write(tmp_path / "winds.csv", "altitude,speed,direction\n0,5,270\n6000,8,280\n")
    write(tmp_path / "s.toml", 'drag_law = "vector"\nwind_table = "winds.csv"\nheading = 90.0\n')
    jump = load_jump(tmp_path / "s.toml")
    # from the west with the aircraft flying east: a tail wind
    assert jump.flat["wind_table"].wind_x[0] == pytest.approx(5.0)
    assert jump.flat["wind_table"].wind_z[0] == pytest.approx(0.0, abs=1e-12)
    write_jump(jump, tmp_path / "again.toml")
    assert load_jump(tmp_path / "again.toml") == jump


@pytest.mark.parametrize(
    "winds",
    ["", "wind_x = 0.0\n", "[wind_table]\naltitude = [0.0, 6000.0]\nwind_x = [0.0, 0.0]\nwind_z = [0.0, 0.0]\n"],
)
def test_a_scenarios_heading_without_winds_along_it_is_the_aircrafts_track(tmp_path, winds):
    # measured before: "heading in s.toml: applies to a speed,direction wind table file or a jump on the map" with
    # no wind or wind_x = 0, and taken beside an inline table of zeros: a file plan and guide fly was refused
    from paratrooper.scenario.file import load_jump

    jump = load_jump(write(tmp_path / "s.toml", 'drag_law = "vector"\nheading = 90.0\n' + winds))
    assert jump.exit.heading == 90.0


def test_options_replace_a_scenario_table(tmp_path, capsys):
    write(tmp_path / "winds.csv", GOOD)
    scenario = write(tmp_path / "s.toml", 'drag_law = "vector"\nwind_table = "winds.csv"\nduration = 70.0\n')
    assert main(["--scenario", str(scenario), "--wind-z", "2", "--json", str(tmp_path / "o.json")]) == 0
    data = json.loads((tmp_path / "o.json").read_text())["parameters"]
    assert data["wind_table"] is None
    assert data["wind_z"] == 2.0


# --- figures ----------------------------------------------------------------------------


@pytest.fixture(scope="module")
def windy():
    return simulate(dataclasses.replace(VECTOR, wind_x=3.0, wind_z=-4.0))


def test_ground_track_marks_the_events_and_draws_the_wind(windy):
    from paratrooper.plotting import plot_ground_track

    drawn = plot_ground_track(windy)
    ax = drawn["ax"]
    assert ax.get_xlabel().startswith("cross-range z")
    assert ax.get_ylabel().startswith("along track x")
    landing = drawn["markers"][-1]
    assert tuple(landing.get_xdata()) == (windy.landing.z,)
    assert tuple(landing.get_ydata()) == (windy.landing.x,)
    u, v = drawn["wind"].U, drawn["wind"].V
    np.testing.assert_allclose(u, -4.0)
    np.testing.assert_allclose(v, 3.0)


def test_3d_and_drift_figures(windy):
    import matplotlib.pyplot as plt

    from paratrooper.plotting import figures_for, plot_drift, plot_trajectory_3d

    drawn = plot_trajectory_3d(windy)
    x, y, z = drawn["lines"][0].get_data_3d()
    np.testing.assert_array_equal(x, windy.z)
    np.testing.assert_array_equal(y, windy.x)
    np.testing.assert_array_equal(z, windy.y)
    with pytest.raises(ParameterError, match="3D Axes"):
        plot_trajectory_3d(windy, ax=plt.figure().add_subplot())
    plt.close("all")
    distance = plot_drift(windy)["lines"][0].get_xdata()
    assert distance[-1] == pytest.approx(windy.landing.drift)
    assert {"ground_track", "trajectory_3d", "drift"} <= set(figures_for(windy))
    assert "ground_track" not in figures_for(simulate(REPORT_JUMP))


@pytest.mark.slow
def test_readme_wind_example(tmp_path, capsys):
    from .conftest import ROOT

    status = main(["simulate", "--scenario", str(ROOT / "examples" / "windy.toml"), "--json", str(tmp_path / "w.json")])
    assert status == 0
    landing = json.loads((tmp_path / "w.json").read_text())["landing"]
    # the docs (Wind and 3D) print this run; its landing must be what they say
    assert landing["x"] == pytest.approx(1450.79, abs=0.01)
    assert landing["z"] == pytest.approx(2003.06, abs=0.01)
    assert "drift 2473.26 m" in capsys.readouterr().out


# --- a whole wind scaled and veered (a forecast's speed and direction error) -------------


def test_veering_a_sounding_is_reading_it_with_turned_directions(tmp_path):
    text = "altitude,speed,direction\n0,5,250\n1000,9,268\n6000,20,290\n"
    plain = read_wind_table(write(tmp_path / "a.csv", text), heading=30.0)
    turned = "altitude,speed,direction\n0,6,275\n1000,10.8,293\n6000,24,315\n"  # 1.2 x speed, +25 degrees
    expected = read_wind_table(write(tmp_path / "b.csv", turned), heading=30.0)
    jump = dataclasses.replace(WHOLE, wind_table=plain, wind_scale=1.2, wind_turn=25.0)
    wx, wz = wind_at(jump, np.array(expected.altitude))
    np.testing.assert_allclose(wx, expected.wind_x, atol=1e-9)
    np.testing.assert_allclose(wz, expected.wind_z, atol=1e-9)


@pytest.mark.slow
def test_scaled_and_veered_table_against_scipy():
    jump = dataclasses.replace(WHOLE, wind_table=TABLE, wind_scale=1.3, wind_turn=-40.0, atmosphere="constant")
    r = simulate(jump)
    ref = reference_jump(jump)
    assert r.opening.fill_time == pytest.approx(ref["fill_time"], rel=FILL_RTOL)
    t, s = ref["landing"]
    assert r.landing.t == pytest.approx(t, abs=T_TOL)
    assert r.landing.x == pytest.approx(s[0], abs=X_TOL)
    assert r.landing.z == pytest.approx(s[2], abs=X_TOL)


def test_wind_scaled_to_zero_is_no_wind():
    calm = dataclasses.replace(WHOLE, wind_table=TABLE, wind_scale=0.0, drag_law="component")
    assert not calm.has_wind
    assert not calm.has_cross_range
    with pytest.raises(ParameterError, match="wind_turn"):
        dataclasses.replace(WHOLE, wind_x=1.0, wind_turn=200.0)


def test_a_table_gives_one_altitude_as_it_gives_an_array():
    # the scalar path (one complex interpolation) against the array path, inside, on the rows and outside
    table = WindTable(altitude=(0.0, 300.0, 1000.0), wind_x=(1.0, -2.0, 4.0), wind_z=(0.5, 3.0, -1.0))
    heights = [-50.0, 0.0, 120.5, 300.0, 999.9, 1000.0, 2000.0]
    wx, wz = table.at(np.array(heights))
    for k, h in enumerate(heights):
        x, z = table.at(h)
        assert float(x) == pytest.approx(float(np.interp(h, table.altitude, table.wind_x)), abs=1e-15)
        assert float(z) == pytest.approx(float(np.interp(h, table.altitude, table.wind_z)), abs=1e-15)
        assert float(x) == wx[k]
        assert float(z) == wz[k]


def test_simulate_says_the_wind_is_held_below_the_tables_lowest_row(tmp_path, capsys, monkeypatch):
    from paratrooper.cli.main import main

    write(tmp_path / "w.csv", "altitude,wind_x,wind_z\n491.038,1,2\n6000,3,4\n")
    argv = ["simulate", "--wind-table", str(tmp_path / "w.csv"), "--ground-elevation", "491", "--drag-law", "vector"]
    assert main([*argv, "--fidelity", "fast", "--quiet"]) == 0
    notes = [line for line in capsys.readouterr().out.splitlines() if line.startswith("note: ")]
    assert notes == [
        "note: the wind below the wind table's lowest row (491.038 m) is held at its value there, down to the "
        "ground at 491 m"
    ]


def test_a_trailing_comma_is_no_cell(tmp_path):
    # a spreadsheet's export ends each row with a comma: an empty cell beyond the header's
    path = write(tmp_path / "w.csv", "altitude,wind_x,wind_z,\n0,1,2,\n5000,3,4,\n")
    assert read_wind_table(path).wind_x == (1.0, 3.0)


def test_a_scenarios_heading_turns_a_typed_speed_direction_table(tmp_path, capsys):
    # the scenario's heading was dropped for the typed --wind-table: "--heading: is needed"
    from paratrooper.cli.main import main

    write(tmp_path / "s.csv", "altitude,speed,direction\n0,5,270\n6000,8,280\n")
    write(tmp_path / "h.toml", 'heading = 30.0\ndrag_law = "vector"\n')
    lines = []
    for extra in (["--scenario", str(tmp_path / "h.toml")], ["--heading", "30", "--drag-law", "vector"]):
        assert main(["simulate", "--wind-table", str(tmp_path / "s.csv"), "--fidelity", "fast", "--quiet", *extra]) == 0
        lines.append([line for line in capsys.readouterr().out.splitlines() if line.startswith("deploy")])
    assert lines[0] == lines[1]


def test_a_scenarios_heading_beside_a_typed_component_table_is_named_in_its_file(tmp_path, capsys):
    # a typed --heading does nothing to a component table in simulate, and is refused naming it; a scenario's
    # heading beside one is the track its components are along (docs/scenarios.md), as beside its own table
    from paratrooper.cli.main import main

    write(tmp_path / "c.csv", "altitude,wind_x,wind_z\n0,1,1\n6000,2,2\n")
    write(tmp_path / "h.toml", 'drag_law = "vector"\n')
    argv = ["simulate", "--wind-table", str(tmp_path / "c.csv"), "--scenario", str(tmp_path / "h.toml")]
    assert main([*argv, "--heading", "30"]) == 2
    assert capsys.readouterr().err == (
        "paratrooper: error: --heading: applies to a speed,direction wind table only; this table has components\n"
    )
    write(tmp_path / "h.toml", 'heading = 30.0\ndrag_law = "vector"\n')
    assert main(argv) == 0


def test_a_table_that_is_not_utf8_names_its_line_and_byte(tmp_path):
    path = tmp_path / "w.csv"
    path.write_bytes("altitude,wind_x,wind_z\n0,1,2\n# vent d'ouest à 5000 m\n5000,3,4\n".encode("latin-1"))
    with pytest.raises(ParameterError, match=r"is text that is not UTF-8: line 3 has the byte 0xe0 .*save it as UTF-8"):
        read_wind_table(path)


@pytest.mark.parametrize("altitude", ["100", None, [1.0, "2"]])
@pytest.mark.parametrize(
    "wind",
    [
        UniformWind(3.0, 1.0),
        PowerProfile(3.0, 0.0),
        WindTable(altitude=(0.0, 1000.0), wind_x=(1.0, 5.0), wind_z=(0.0, 2.0)),
    ],
    ids=["uniform", "power", "table"],
)
def test_a_wind_is_asked_at_a_height_not_at_text(wind, altitude):
    # measured before: "100" was read as 100 m and None as NaN
    with pytest.raises(TypeError, match="^altitude must be a number or an array of numbers"):
        wind.at(altitude)


@pytest.mark.parametrize(
    ("changes", "parameter", "peak"),
    [
        # the log law of a 10-m roughness, 20 m/s at 10.5 m: 20·ln(5000/10)/ln(10.5/10) at the exit
        (
            dict(wind_x=20.0, wind_profile="log", wind_roughness=10.0, wind_reference_height=10.5),
            "wind_profile",
            20.0 * math.log(500.0) / math.log(1.05),
        ),
        # a power law of exponent 1 grows as the height: 5 m/s at 10 m is 2500 m/s at 5000 m
        (dict(wind_x=5.0, wind_profile="power", wind_exponent=1.0), "wind_profile", 2500.0),
        (dict(wind_x=150.0, wind_scale=10.0), "wind_scale", 1500.0),
    ],
    ids=["log", "power", "scaled"],
)
def test_a_wind_beyond_the_components_limit_aloft_is_refused_by_what_made_it(changes, parameter, peak):
    # measured before: the log law's 2546 m/s ran, deploying at vx = 2206 m/s and drifting 546 km; the scaled
    # uniform wind was refused only when first used, blamed on wind_x with 1500
    with pytest.raises(ParameterError) as info:
        REPORT_JUMP.with_(drag_law="vector", **changes)
    assert info.value.parameter == parameter
    said = float(re.search(r"(?:blows|to) ([0-9.e+]+) m/s", info.value.message).group(1))
    assert said == pytest.approx(peak, rel=1e-3)


def test_a_profile_within_the_limit_at_the_exit_runs():
    # 20 m/s at 10 m under the 1/7 power law is 20·500^(1/7) = 48.9 m/s at 5000 m
    jump = REPORT_JUMP.with_(drag_law="vector", wind_x=20.0, wind_profile="power")
    assert jump.wind.at(5000.0)[0] == pytest.approx(20.0 * 500.0 ** (1.0 / 7.0), rel=1e-12)
