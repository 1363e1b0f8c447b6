"""``paratrooper guide``: outputs, bad input (exit 2, one line, nothing written) and failed solves (exit 1)."""

from __future__ import annotations

import json
import math
import re
import subprocess
import sys
from pathlib import Path

import pytest

from paratrooper.cli.main import main
from paratrooper.gekko import guide as guidance
from paratrooper.physics.glide import RAM_AIR

from .conftest import ROOT


def _error_line(capsys) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    return err[0]


@pytest.mark.parametrize(
    ("argv", "option"),
    [
        (["--open-altitude", "0", "--target", "1", "2"], "--open-altitude"),
        (["--open-altitude", "-50", "--target", "1", "2"], "--open-altitude"),
        (["--open-altitude", "500", "--target", "1", "2", "--glide-ratio", "0"], "--glide-ratio"),
        (["--open-altitude", "500", "--target", "1", "2", "--glide-ratio", "-2"], "--glide-ratio"),
        (["--open-altitude", "500", "--target", "1", "2", "--airspeed", "0"], "--airspeed"),
        (["--open-altitude", "500", "--target", "1", "2", "--max-turn-rate", "0"], "--max-turn-rate"),
        (["--open-altitude", "500", "--target", "1", "2", "--final-approach", "500"], "--final-approach"),
        (["--open-altitude", "500", "--target", "1", "2", "--final-approach", "-5"], "--final-approach"),
        # into the wind, and there is none: the final was dropped without a word
        (["--open-altitude", "500", "--target", "1", "2", "--final-approach", "20"], "--final-approach"),
        (["--open-altitude", "500", "--reachable-area", "2"], "--reachable-area"),
        (["--open-altitude", "500"], "--target"),
        (["--open-altitude", "500", "--target", "1", "2", "--brakes", "0.5"], "--brakes"),
        (["--open-altitude", "500", "--target", "1", "2", "--wind-scale", "-1", "--wind-x", "2"], "--wind-scale"),
        (["--open-altitude", "500", "--target", "1", "2", "--ground-elevation", "-6000"], "--ground-elevation"),
        (["--open-altitude", "60000", "--target", "1", "2"], "--open-altitude"),
        (["--open-altitude", "49900", "--target", "1", "2", "--ground-elevation", "200"], "--open-altitude"),
        (["--open-altitude", "500", "--target", "1", "2", "--mass", "0"], "--mass"),
        (["--open-altitude", "500", "--target", "1", "2", "--gravity", "50"], "--gravity"),
        (["--open-altitude", "500", "--target", "1", "2", "--open-heading", "400"], "--open-heading"),
        (["--open-altitude", "500", "--target", "1", "2", "--start", "0", "2e6"], "--start"),
        (["--open-altitude", "500", "--target", "1", "nan"], "--target"),
        (["--open-altitude", "500", "--target", "1", "2", "--roll-time", "-1"], "--roll-time"),
        (["--open-altitude", "500", "--target", "1", "2", "--step", "1e-9"], "--step"),  # past MAX_ELEMENTS
        (["--open-altitude", "500", "--target", "1", "2", "--step", "0"], "--step"),
        (["--open-altitude", "500", "--target", "1", "2", "--hit-tolerance", "0"], "--hit-tolerance"),
        (["--open-altitude", "500", "--target", "1", "2", "--hit-tolerance", "1e6"], "--hit-tolerance"),
        (["--open-altitude", "500", "--reachable-area", "3", "--step", "0.1"], "--step"),  # 99 s: at least 0.166
    ],
)
def test_bad_input_exits_2_with_one_line_and_writes_nothing(argv, option, capsys, tmp_path):
    out = tmp_path / "guide.json"
    figures = tmp_path / "figures"
    status = main(["guide", *argv, "--json", str(out), "--figures", str(figures)])
    assert status == 2
    line = _error_line(capsys)
    assert option in line
    assert not out.exists()
    assert not figures.exists()


def test_missing_output_folder_is_refused_before_solving(capsys, tmp_path):
    status = main(["guide", "--open-altitude", "500", "--target", "1", "2", "--json", str(tmp_path / "no" / "g.json")])
    assert status == 2
    assert "--json" in _error_line(capsys)


def test_failed_solve_exits_1_with_its_reason_and_writes_nothing(capsys, tmp_path):
    out = tmp_path / "guide.json"
    argv = ["guide", "--open-altitude", "300", "--target", "-200", "100", "--wind-x", "3", "--max-iter", "1"]
    status = main([*argv, "--json", str(out)])
    assert status == 1
    line = _error_line(capsys)
    assert "iteration limit of 1 (--max-iter)" in line
    assert len(line) < 300
    assert not out.exists()


@pytest.mark.slow
def test_guide_writes_json_and_figures(subprocess_env, tmp_path):
    out = tmp_path / "guide.json"
    figures = tmp_path / "figures"
    command = [sys.executable, "-m", "paratrooper", "guide", "--canopy", "ram-air", "--open-altitude", "300"]
    command += ["--target", "400", "-150", "--wind-x", "-2", "--final-approach", "10", "--reachable-area", "6"]
    command += ["--json", str(out), "--figures", str(figures)]
    done = subprocess.run(command, env=subprocess_env, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    data = json.loads(out.read_text())
    assert data["reachable"] is True
    assert data["miss_distance"] < 1.0
    assert set(data["landing"]) >= {"t", "x", "z"}
    assert len(data["reachable_area"]) == 6
    times = [row[0] for row in data["heading"]]
    assert times == sorted(times)
    final = [h for t, h in data["heading"] if t >= data["landing"]["t"] - 10.0 - 1e-9]
    into_wind = 0.0  # a wind toward -x blows from +x: into it is heading 0
    # within the full turn rate over the switch element at the gate
    tolerance = RAM_AIR.max_turn_rate * guidance.SWITCH_WIDTH
    assert len(final) >= 2  # else the final approach is not checked
    assert [h for h in final if abs((h - into_wind + 180.0) % 360.0 - 180.0) >= tolerance] == []
    assert math.isclose(data["final_heading"] % 360.0, into_wind, abs_tol=1e-9)
    assert (figures / "guided_track.png").is_file()
    assert (figures / "heading.png").is_file()
    assert "reachable" in done.stdout


def test_simulate_flies_a_preset_on_a_heading_table_through_the_runner(tmp_path, capsys):
    programme = tmp_path / "programme.csv"
    programme.write_text("t,heading\n0,0\n5,90\n")
    out, table = tmp_path / "jump.json", tmp_path / "jump.csv"
    argv = ["simulate", "--canopy", "ram-air", "--heading-programme", str(programme), "--altitude", "700"]
    argv += ["--deploy-time", "5", "--duration", "ground", "--wind-x", "2", "--json", str(out), "--csv", str(table)]
    assert main(argv) == 0
    data = json.loads(out.read_text())
    assert data["parameters"]["glide_canopy"]["heading_programme"] == [[0.0, 0.0], [5.0, 90.0]]
    assert data["parameters"]["drag_law"] == "vector"
    # flying along +z after the turn: the landing is far right of the track
    assert data["landing"]["z"] > 0.5 * RAM_AIR.airspeed * (data["landing"]["t"] - 5.0 - 10.0)
    assert table.read_text().splitlines()[0].startswith("t,x,y,z")


@pytest.mark.parametrize(
    ("argv", "option"),
    [
        (["--canopy", "mc6", "--glide-ratio", "0"], "--glide-ratio"),
        (["--canopy", "mc6", "--glide-ratio", "-1"], "--glide-ratio"),
        (["--canopy", "mc6", "--canopy-airspeed", "0"], "--canopy-airspeed"),
        (["--canopy", "mc6", "--max-turn-rate", "0"], "--max-turn-rate"),
        (["--canopy", "glide", "--glide-ratio", "3"], "--canopy-airspeed"),
        (["--canopy", "mc6", "--heading-programme", "north"], "--heading-programme"),
        (["--canopy", "mc6", "--fill-time", "-2"], "--fill-time"),
        (["--canopy", "ram-air", "--fill-time", "auto"], "--fill-time"),
        (["--canopy", "mc6", "--drag-law", "component"], "--drag-law"),
        (["--glide-ratio", "3"], "--canopy"),
        (["--canopy", "mc6", "--max-turn-rate", "5", "--heading-programme", "PROGRAMME"], "--heading-programme"),
    ],
)
def test_simulate_bad_gliding_canopy_exits_2_with_one_line_and_writes_nothing(argv, option, capsys, tmp_path):
    programme = tmp_path / "programme.csv"
    programme.write_text("t,heading\n0,0\n1,90\n")
    argv = [str(programme) if a == "PROGRAMME" else a for a in argv]
    out = tmp_path / "jump.json"
    status = main(["simulate", *argv, "--json", str(out)])
    assert status == 2
    line = _error_line(capsys)
    assert option in line
    assert not out.exists()


@pytest.mark.slow
def test_simulate_a_failed_glide_solve_exits_1_and_writes_nothing(monkeypatch, capsys, tmp_path):
    from paratrooper.gekko import glide

    declare = glide.GlideDrag.declare_lift

    def infeasible(self, m, jump, c, time, shared):
        m.Equation(m.Var(value=0.0) ** 2 == -1.0)  # no real solution: the glide's solve fails
        return declare(self, m, jump, c, time, shared)

    monkeypatch.setattr(glide.GlideDrag, "declare_lift", infeasible)
    out = tmp_path / "jump.json"
    status = main(["simulate", "--canopy", "mc6", "--altitude", "600", "--deploy-time", "3", "--json", str(out)])
    assert status == 1
    line = _error_line(capsys)
    assert "solve failed" in line
    assert not out.exists()


@pytest.mark.parametrize(
    ("argv", "option"),
    [
        (["--glide-ratio", "3"], "--canopy"),
        (["--canopy", "glide", "--glide-ratio", "3"], "--canopy-airspeed"),
        (["--canopy", "mc6", "--max-turn-rate", "0"], "--max-turn-rate"),
        (["--canopy", "mc6", "--heading-programme", "north"], "--heading-programme"),
    ],
)
def test_dispersion_bad_gliding_canopy_exits_2_with_one_line_and_writes_nothing(argv, option, capsys, tmp_path):
    out = tmp_path / "d.json"
    status = main(["dispersion", *argv, "--vary", "mass=normal:80:5", "--samples", "2", "--json", str(out)])
    assert status == 2
    assert option in _error_line(capsys)
    assert not out.exists()


@pytest.mark.slow
def test_dispersion_flies_the_gliding_canopy_as_scipy_does(tmp_path, capsys):
    """Each sample of a gliding-canopy dispersion lands where scipy's free fall and glide of its jump land."""
    import csv

    from paratrooper import REPORT_JUMP
    from paratrooper.physics.glide import MC6

    from .test_glide_jump import _numbers, reference_glide

    table = tmp_path / "samples.csv"
    argv = ["dispersion", "--canopy", "mc6", "--heading-programme", "90", "--altitude", "1200", "--deploy-time", "8"]
    argv += ["--wind-x", "3", "--wind-z", "-1", "--fidelity", "accurate", "--vary", "mass=choice:70:95"]
    assert main([*argv, "--samples", "2", "--seed", "3", "--csv", str(table), "--quiet"]) == 0
    rows = list(csv.DictReader(table.read_text().splitlines()))
    assert len(rows) == 2  # else the loop below checks nothing
    assert {float(r["mass"]) for r in rows} <= {70.0, 95.0}
    for row in rows:
        jump = REPORT_JUMP.with_(
            canopy=MC6.with_(heading_programme=90.0),
            drag_law="vector",
            altitude=1200.0,
            deploy_time=8.0,
            wind_x=3.0,
            wind_z=-1.0,
            mass=float(row["mass"]),
            duration=math.inf,
        )
        t, x, z, *_ = reference_glide(jump, _numbers(MC6), [[0.0, 90.0]], MC6.fill_time)
        # as the runner's single jump against the same reference (tests/test_glide_jump.py)
        assert float(row["landing_t"]) == pytest.approx(t, abs=1e-3)
        assert float(row["landing_x"]) == pytest.approx(x, abs=2e-3)
        assert float(row["landing_z"]) == pytest.approx(z, abs=2e-3)


@pytest.mark.parametrize("workers", ["0", "100000"])
def test_guides_workers_are_bounded_in_the_words_of_every_subcommand(workers, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["guide", "--open-altitude", "500", "--reachable-area", "4", "--workers", workers]) == 2
    guide = _error_line(capsys)
    assert main(["dispersion", "--vary", "mass=uniform:70:90", "--samples", "2", "--workers", workers]) == 2
    assert guide == _error_line(capsys)
    assert guide == f"paratrooper: error: --workers: must be a whole number from 1 to 1024, got {workers}"


def test_a_hit_tolerance_out_of_range_is_refused_before_the_scenarios_jump_is_simulated(monkeypatch, capsys):
    from paratrooper.gekko import session

    def no_solve(self, **kwargs):
        raise AssertionError("a solve ran before the options were checked")

    monkeypatch.setattr(session.GekkoSession, "solve", no_solve)
    scenario = str(Path(__file__).resolve().parent.parent / "examples" / "windy.toml")
    status = main(["guide", "--scenario", scenario, "--target", "1", "2", "--hit-tolerance", "1e6"])
    assert status == 2
    assert _error_line(capsys) == (
        "paratrooper: error: --hit-tolerance: must be a finite number > 0 and <= 10000 [m], got 1000000.0"
    )


def test_a_short_wind_table_is_said_against_the_opening(tmp_path, capsys):
    # a flight leaves at the opening: "the exit altitude" named what guide has no option for
    table = tmp_path / "w.csv"
    table.write_text("altitude,wind_x,wind_z\n0,1,0\n300,2,0\n")
    assert main(["guide", "--open-altitude", "600", "--target", "10", "0", "--wind-table", str(table)]) == 2
    assert capsys.readouterr().err == (
        "paratrooper: error: --wind-table: must span the ground (0 m) to the opening (600 m), its lowest row at most "
        "250 m above the ground; it covers 0 to 300 m\n"
    )


def _no_solve(monkeypatch):
    from paratrooper.gekko import session

    def no_solve(self, **kwargs):
        raise AssertionError("a solve ran before the options were checked")

    monkeypatch.setattr(session.GekkoSession, "solve", no_solve)


def test_workers_without_a_reachable_area_are_refused(monkeypatch, capsys):
    _no_solve(monkeypatch)
    assert main(["guide", "--open-altitude", "1000", "--target", "1", "1", "--workers", "3"]) == 2
    assert _error_line(capsys) == (
        "paratrooper: error: --workers: is for --reachable-area, which is not given: "
        "give --reachable-area too, or leave --workers out"
    )


GLIDE = str(Path(__file__).resolve().parent.parent / "examples" / "glide.toml")


@pytest.mark.parametrize(
    "flight",
    [
        ["--open-altitude", "1000"],
        ["--open-altitude", "1000", "--brakes", "0"],
        ["--scenario", GLIDE],  # its canopy flies with its brakes off: refused before the jump is simulated
    ],
)
def test_a_full_brake_point_is_refused_for_a_canopy_flown_without_brakes(flight, monkeypatch, capsys):
    _no_solve(monkeypatch)
    argv = ["guide", *flight, "--target", "1", "1"]
    assert main([*argv, "--brake-airspeed", "2", "--brake-glide-ratio", "0.5"]) == 2
    assert _error_line(capsys) == (
        "paratrooper: error: --brake-airspeed: is the full-brake point, and the canopy flies with its brakes off: "
        "give --brakes B (above 0, up to 1) too, or leave --brake-airspeed out"
    )


def test_a_straight_flights_headings_are_printed_from_0_to_below_360_and_its_rate_as_0(monkeypatch, capsys, tmp_path):
    # a straight flight's headings a hair below 0 were printed "0.0 -> 360.0" at a rate of "-0.00"
    import dataclasses

    import numpy as np

    solve = guidance.guide

    def straight(*args, **kwargs):
        result = solve(*args, **kwargs)
        below = -2e-9 * result.t / result.t[-1]  # [degrees]
        landing = dataclasses.replace(result.landing, heading=-2e-9)
        return dataclasses.replace(result, heading=np.asarray(below), landing=landing)

    monkeypatch.setattr(guidance, "guide", straight)
    out = tmp_path / "g.json"
    # 5 km is out of the MC-6's reach from 300 m: the flight goes straight toward it, and the run exits 1
    assert main(["guide", "--open-altitude", "300", "--target", "5000", "0", "--json", str(out)]) == 1
    # the JSON's landing heading is a compass heading too (it wrote -93.03 for 266.97)
    assert json.loads(out.read_text())["landing"]["heading"] == pytest.approx(360.0 - 2e-9, abs=1e-12)
    lines = [line for line in capsys.readouterr().out.splitlines() if not line.startswith("wrote ")]
    rows = lines[lines.index(next(line for line in lines if line.startswith("heading programme"))) + 2 :]
    assert [row.split()[2:] for row in rows] == [["0.00", "0.0", "->", "0.0"]]
    landing = next(line for line in lines if line.startswith("landing"))
    assert landing.endswith(", heading 0.0 deg")


def test_a_final_approach_in_a_calm_below_a_wind_says_the_calm_is_its_own(tmp_path, capsys):
    # 5 m/s above 300 m, calm below 200 m: the final's 20 s at the MC-6's 5.03 m/s sink are below 101 m
    table = tmp_path / "w.csv"
    table.write_text("altitude,wind_x,wind_z\n0,0,0\n200,0,0\n300,5,0\n2000,5,0\n")
    argv = ["guide", "--open-altitude", "1000", "--target", "1", "1", "--wind-table", str(table)]
    assert main([*argv, "--final-approach", "20"]) == 2
    assert _error_line(capsys) == (
        "paratrooper: error: --final-approach: is flown into the wind, and there is none over its 20 s, "
        "below 101 m above the ground: leave it at 0"
    )


@pytest.mark.slow
def test_the_target_and_the_wind_are_on_fixed_axes_whatever_the_opening_heading(tmp_path, capsys):
    # opening toward +z (90 deg), the target 200 m along x is 200 m along x: --open-heading turns the canopy only
    out = tmp_path / "g.json"
    argv = ["guide", "--open-altitude", "300", "--open-heading", "90", "--target", "200", "0", "--json", str(out)]
    assert main(argv) == 0
    landing = json.loads(out.read_text())["landing"]
    assert landing["x"] == pytest.approx(200.0, abs=1.0)
    assert landing["z"] == pytest.approx(0.0, abs=1.0)


def test_the_help_says_the_axes_are_fixed(monkeypatch, capsys):
    monkeypatch.setenv("COLUMNS", "2000")  # no line broken inside an option's name
    assert main(["guide", "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    assert "x along the opening heading" not in text
    assert "(guide: the opening heading" not in text
    assert "--open-heading degrees from +x toward +z, which turns the canopy and not the axes" in text
    assert "--wind-x M_S wind toward local +x, whatever the canopy's heading (on the map toward --heading;" in text


@pytest.mark.slow  # 30 s: two guidance solves of a long flight
def test_a_target_on_the_landing_of_a_solution_ending_above_the_ground_is_reachable(capsys):
    # the miss was measured at the horizon's end, 2 m up: "NOT reachable, miss 3.318 m" beside a landing on the target
    sounding = Path(__file__).resolve().parents[1] / "examples" / "sounding.csv"
    argv = ["guide", "--canopy", "mc6", "--open-altitude", "1000", "--heading", "90", "--wind-table", str(sounding)]
    assert main([*argv, "--target", "1558.47", "-1e-6", "--quiet"]) == 0
    line = next(x for x in capsys.readouterr().out.splitlines() if x.startswith("target"))
    assert ": reachable, miss distance " in line


class _Timed:
    """A standard error that notes when each line was written."""

    def __init__(self) -> None:
        self.lines: list[tuple[float, str]] = []

    def write(self, text: str) -> int:
        import time

        self.lines.extend((time.monotonic(), line) for line in text.splitlines() if line.strip())
        return len(text)

    def flush(self) -> None:
        pass

    def isatty(self) -> bool:
        return False


def test_the_first_progress_line_comes_one_interval_after_the_guidance_starts(monkeypatch):
    # a progress of each phase, started with it: a guidance just shorter than the interval, then the area, ran
    # almost two intervals without a line
    import time

    from paratrooper.cli import options
    from paratrooper.errors import ParameterError

    interval = 0.5
    monkeypatch.setattr(options, "PROGRESS_INTERVAL", interval)
    started: list[float] = []

    def guidance_of_little_time(*args, **kwargs):
        started.append(time.monotonic())
        time.sleep(0.7 * interval)

    def area_of_three_directions(*args, progress=None, **kwargs):
        for done in (1, 2, 3):
            time.sleep(0.7 * interval)
            progress(done)
        raise ParameterError("reachable_area", "stands in for the area")  # nothing more to see

    monkeypatch.setattr(guidance, "guide", guidance_of_little_time)
    monkeypatch.setattr(guidance, "reachable_area", area_of_three_directions)
    err = _Timed()
    monkeypatch.setattr(sys, "stderr", err)
    main(["guide", "--open-altitude", "500", "--target", "100", "0", "--reachable-area", "3"])
    first = next(t for t, line in err.lines if not line.startswith("paratrooper: error:"))
    assert first - started[0] < 1.6 * interval


WEATHER = ["--weather", str(ROOT / "tests" / "data" / "era5-euroc-excerpt.nc"), "--time", "2022-10-14T12:00Z"]


def test_a_weather_without_the_opening_on_the_map_asks_for_open_at_and_the_direction_of_x(capsys):
    # guide's --heading is the direction of local +x at the opening, not an aircraft's track
    argv = ["guide", "--open-altitude", "1000", "--target", "100", "0", *WEATHER]
    assert main(argv) == 2
    assert _error_line(capsys) == (
        "paratrooper: error: --weather: needs the opening point on the map: give --open-at LAT LON and --heading DEG "
        "(the true direction of local +x at the opening)"
    )


def test_a_weather_at_the_opening_without_heading_asks_for_the_direction_of_x(capsys):
    argv = ["guide", "--open-altitude", "1000", "--target", "100", "0", "--open-at", "39.45", "-8.3", *WEATHER]
    assert main(argv) == 2
    assert _error_line(capsys) == (
        "paratrooper: error: --heading: --open-at and --weather need the true direction of local +x at the opening: "
        "give --heading DEG (0 to 360)"
    )


def test_a_whole_jumps_track_on_the_map_is_the_scenarios_heading_where_none_is_typed(tmp_path):
    # measured before: "--heading: --exit needs the aircraft's true track", the scenario's heading = 30 unread
    from paratrooper.cli.guide import _frame
    from paratrooper.cli.main import build_parser

    scenario = tmp_path / "g.toml"
    scenario.write_text(
        "heading = 30.0\n" + (Path(__file__).parent.parent / "examples" / "glide.toml").read_text("utf-8")
    )
    argv = ["guide", "--scenario", str(scenario), "--exit", "45", "7", "--target", "10", "10"]
    frame = _frame(build_parser().parse_args(argv))
    assert (frame.origin.lat, frame.origin.lon, frame.heading) == (45.0, 7.0, 30.0)
    typed = _frame(build_parser().parse_args([*argv, "--heading", "40"]))
    assert typed.heading == 40.0


def test_the_canopy_line_gives_the_speeds_flown_at_the_jumpers_mass(capsys):
    # measured before: "airspeed 5.14 m/s, sink 5.03 m/s" (the MC-6's at its reference mass of 144.3 kg) for an
    # 80-kg jumper flying at 3.83 and 3.74 m/s, the mass nowhere said
    import math
    import re

    from paratrooper.physics.atmosphere import STANDARD_GRAVITY
    from paratrooper.physics.glide import MC6

    assert (
        main(["guide", "--canopy", "mc6", "--mass", "80", "--open-altitude", "150", "--target", "50", "0", "--quiet"])
        == 0
    )
    out = capsys.readouterr().out
    found = re.search(r"^canopy MC-6: airspeed ([\d.]+) m/s, sink ([\d.]+) m/s .* at 80 kg and", out, re.MULTILINE)
    assert found is not None
    # steady gliding speeds grow as the square root of the weight the wing carries
    k = math.sqrt(80.0 * 9.81 / (MC6.reference_mass * STANDARD_GRAVITY))
    v, s = MC6.trim
    assert float(found.group(1)) == pytest.approx(k * v, abs=0.005)
    assert float(found.group(2)) == pytest.approx(k * s, abs=0.005)


@pytest.mark.parametrize("step", ["1e-9", "1e-320"])
def test_a_step_too_fine_says_the_least_step_without_an_infinite_count(capsys, step):
    # measured before: "1e-320 s would cut the 159.1 s under canopy into inf elements"
    assert main(["guide", "--open-altitude", "500", "--target", "1", "2", "--step", step]) == 2
    line = _error_line(capsys)
    assert "inf" not in line
    assert re.search(r"into more than the \d+ elements allowed: give at least [\d.]+ s$", line), line


def test_a_typed_turn_rate_over_a_scenarios_canopy_is_not_held_to_its_programme_guide_never_flies(monkeypatch):
    # measured before: "glide_canopy.heading_programme in examples/glide.toml: turns at 18 degrees/s from t = 0 s,
    # more than the canopy's max_turn_rate of 10 degrees/s", where --canopy mc6 of the same canopy solved
    class Reached(BaseException):
        pass

    def solve(flight, aim, **kwargs):
        raise Reached(flight.canopy)

    monkeypatch.setattr(guidance, "guide", solve)
    scenario = Path(__file__).resolve().parent.parent / "examples" / "glide.toml"
    with pytest.raises(Reached) as given:
        main(["guide", "--scenario", str(scenario), "--target", "500", "0", "--max-turn-rate", "10", "--quiet"])
    assert given.value.args[0].max_turn_rate == 10.0
