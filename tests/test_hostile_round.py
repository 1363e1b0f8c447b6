"""What a hostile round over every subcommand still found: each case its one line, its status, nothing written.

The CLI runs in this process through :func:`paratrooper.cli.main`; a case
that must be refused before any solve makes a solve fail the test.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from paratrooper.cli.main import main
from paratrooper.errors import OutputError, ParameterError, WeatherError
from paratrooper.io.geo import read_polygon
from paratrooper.planning.plan import DropZone

PLAN = ["plan", "--fidelity", "fast", "--quiet", "--target-at", "45", "7"]
PLAN += ["--heading", "30", "--drag-law", "vector", "--wind-x", "3"]
#: A plan's Monte Carlo settings, beside a drop zone and --vary (a plan without one refuses them)
SEEDED = ["--seed", "1", "--workers", "1"]
VARY = ["--vary", "mass=normal:80:5", "--samples", "4"]
SQUARE = '{"type":"Polygon","coordinates":[[[7,45],[7.01,45],[7.01,45.01],[7,45.01],[7,45]]]}'


def refused(argv: list[str], capsys, status: int = 2) -> str:
    """Run `argv`, check its status and that it printed one line on stderr; return the line."""
    assert main(argv) == status
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    return lines[0]


def scenario_refused(tmp_path: Path, capsys, text: str, *options: str) -> tuple[Path, str]:
    """Write the scenario `text` and run ``simulate --scenario`` on it with `options`: the file and the one line refused."""
    path = tmp_path / "s.toml"
    path.write_text(text)
    return path, refused(["simulate", "--scenario", str(path), *options], capsys)


@pytest.fixture
def no_solve(monkeypatch):
    """Any GEKKO solve fails the test: the case must be refused before one."""

    def solve(*args, **kwargs):
        raise AssertionError("a solve ran before the input was checked")

    import paratrooper.gekko.simulation as simulation

    monkeypatch.setattr(simulation, "simulate", solve)


# --- a refused write after the work: status 1, the option typed -----------------------------


@pytest.mark.parametrize("error", [OutputError, WeatherError, ParameterError])
def test_a_renamed_error_keeps_its_class(error):
    renamed = error("output", "cannot write 'x'").renamed("--kml")
    assert type(renamed) is error
    assert str(renamed) == "--kml: cannot write 'x'"


def test_guides_refused_write_after_the_work_is_status_1(monkeypatch, capsys):
    import paratrooper.cli.guide as cli_guide

    def full_disk(args):
        raise OutputError("--json", "cannot write 'o.json': No space left on device")

    monkeypatch.setattr(cli_guide, "_run", full_disk)
    line = refused(["guide", "--open-altitude", "300", "--target", "1", "1"], capsys, status=1)
    assert line == "paratrooper: error: --json: cannot write 'o.json': No space left on device"


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full")
# a KML is refused under any name but .kml, /dev/full's too (tests/test_cli_f.py): a full disk is the GeoJSON's
@pytest.mark.parametrize("option", ["--geojson"])
def test_a_map_output_on_a_full_disk_names_its_option(option, capsys):
    argv = ["simulate", "--fidelity", "fast", "--exit", "45", "7", "--heading", "30", option, "/dev/full"]
    line = refused(argv, capsys, status=1)
    assert line == f"paratrooper: error: {option}: cannot write '/dev/full': No space left on device"


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full")
def test_a_plans_json_on_a_full_disk_names_its_option(capsys):
    line = refused([*PLAN, "--json", "/dev/full"], capsys, status=1)
    assert line == "paratrooper: error: --json: cannot write '/dev/full': No space left on device"


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full")
@pytest.mark.parametrize("argv", [["size"], ["simulate", "--fidelity", "fast"]], ids=["size", "simulate"])
def test_a_full_disk_under_the_standard_output_is_one_line_after_the_work(argv, subprocess_env):
    # the console script's own process: its output is block-buffered onto /dev/full, so the write fails late
    with open("/dev/full", "w") as full:
        done = subprocess.run(
            [sys.executable, "-m", "paratrooper", *argv], stdout=full, stderr=subprocess.PIPE, text=True,
            env=subprocess_env, timeout=120,
        )  # fmt: skip
    assert done.returncode == 1
    assert done.stderr == "paratrooper: error: cannot write the standard output: No space left on device\n"


@pytest.mark.parametrize(
    ("typed", "option"),
    [
        (["--brakes", "0.5"], "--brakes"),
        (["--glide-ratio", "3"], "--glide-ratio"),
        (["--canopy-airspeed", "10"], "--canopy-airspeed"),  # not --airspeed, the aircraft's option
        (["--heading-programme", "90"], "--heading-programme"),
    ],
)
def test_a_gliding_canopys_option_without_one_names_the_option_typed(typed, option, capsys, no_solve):
    line = refused(["simulate", *typed], capsys)
    assert (
        line
        == f"paratrooper: error: {option}: is a gliding canopy's option: it needs --canopy glide, mc6, ram-air or sport"
    )


def test_plan_and_dispersion_refuse_a_bad_centre_with_the_same_words(capsys, no_solve):
    # one rule for the nominal jump of the uncertain inputs: named by the --vary typed, not by --mass
    vary = ["--vary", "mass=normal:-5:1", "--samples", "3"]
    planned = refused([*PLAN, *SEEDED, *vary, "--dz-radius", "500"], capsys)
    dispersed = refused(["dispersion", "--drag-law", "vector", *vary, "--seed", "1"], capsys)
    assert planned == dispersed
    assert planned.startswith("paratrooper: error: --vary mass=normal:-5:1: its centre -5 is not allowed: ")


def test_a_scenario_key_missing_beside_one_it_gives_is_the_files_to_mend(tmp_path, capsys, no_solve):
    scenario, line = scenario_refused(tmp_path, capsys, "canopy_diameter = 7.0\n")
    assert line == f"paratrooper: error: canopy_cd in {scenario}: canopy_diameter and canopy_cd go together: give both"


def test_an_uncertainty_table_whose_every_sample_is_invalid_is_named_by_the_table(tmp_path, capsys, no_solve):
    scenario = tmp_path / "s.toml"
    scenario.write_text('[uncertainty]\nmass = { distribution = "normal", mean = 90, std = 1e308 }\n')
    line = refused(["dispersion", "--samples", "3", "--seed", "1", "--scenario", str(scenario)], capsys)
    assert line.startswith(
        f"paratrooper: error: uncertainty.mass in {scenario}: every sample is invalid, e.g. sample 0: "
    )


@pytest.mark.parametrize(
    ("text", "option", "named"),
    [
        ('[numerics]\nfidelity = "ultra"\n', ["--fidelity", "fast"], "numerics.fidelity in {path}: must be one of"),
        ("mass = -5.0\n", ["--mass", "80"], "mass in {path}: must be a finite number >= 0.1"),
    ],
    ids=["fidelity", "mass"],
)
def test_a_scenario_value_an_option_overrides_is_still_checked(text, option, named, tmp_path, capsys, no_solve):
    scenario, line = scenario_refused(tmp_path, capsys, text, *option)
    assert line.startswith("paratrooper: error: " + named.format(path=scenario))


def test_an_absent_optional_value_an_option_gives_is_no_error(tmp_path, capsys):
    # TOML's false is "none": --deploy-time then gives the jump one
    scenario = tmp_path / "s.toml"
    scenario.write_text("deploy_time = false\ndeploy_altitude = 1000.0\n")
    assert main(["simulate", "--fidelity", "fast", "--scenario", str(scenario), "--deploy-time", "50"]) == 0


@pytest.mark.parametrize(
    ("option", "value", "message"),
    [
        # found by the fuzz test: 3e-112 m/s passed "> 0", and the drag area's u³ underflowed to 0
        ("--canopy-airspeed", "3.16012e-112", "--airspeed: must be a finite number >= 0.1 and <= 100 [m/s]"),
        # and a glide ratio of 1e-297 made the sink rate V/g overflow
        ("--glide-ratio", "1.90562e-297", "--glide-ratio: must be a finite number >= 0.01 and <= 12 [-]"),
    ],
)
def test_a_canopy_too_slow_or_too_steep_to_fly_is_refused_not_divided_by(option, value, message, capsys, no_solve):
    argv = ["guide", "--open-altitude", "600", "--reachable-area", "3", option, value]
    line = refused(argv, capsys)
    assert line == f"paratrooper: error: {message}, got {value}"


# --- the drop zone ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("option", "value", "limit"),
    [
        ("--dz-radius", "1e308", "1e+06 [m]"),
        ("--max-ground-wind", "151", "150 [m/s]"),
        ("--max-drift", "1e308", "1e+06 [m]"),
    ],
)
def test_a_plans_limits_are_checked_before_any_solve(option, value, limit, capsys, no_solve, tmp_path):
    out = tmp_path / "o.json"
    zone = [] if option == "--dz-radius" else ["--dz-radius", "300"]
    line = refused([*PLAN, *SEEDED, *VARY, *zone, option, value, "--json", str(out)], capsys)
    assert line.startswith(f"paratrooper: error: {option}: must be a finite number > 0 and <= {limit}, got ")
    assert not out.exists()


def test_the_library_refuses_a_drop_zone_wider_than_the_map_frame():
    with pytest.raises(ParameterError, match=r"^dz_radius: must be a finite number > 0 and <= 1e\+06 \[m\]"):
        DropZone(radius=2e7)


def test_a_polygon_nested_too_deep_is_one_error_not_a_recursion(tmp_path):
    path = tmp_path / "p.geojson"
    path.write_text("[" * 100_000 + "]" * 100_000)
    with pytest.raises(ParameterError, match="nests arrays or objects too deep"):
        read_polygon(path, "--dz-polygon")


def test_a_polygon_whose_ring_crosses_itself_is_refused(tmp_path):
    path = tmp_path / "p.geojson"
    path.write_text('{"type":"Polygon","coordinates":[[[7,45],[7.01,45.01],[7.01,45],[7,45.01],[7,45]]]}')
    with pytest.raises(ParameterError, match="the ring crosses itself"):
        read_polygon(path, "--dz-polygon")


def test_a_polygon_across_the_antimeridian_is_one_simple_ring(tmp_path):
    path = tmp_path / "p.geojson"
    path.write_text(
        '{"type":"Polygon","coordinates":[[[179.99,45],[-179.99,45],[-179.99,45.01],[179.99,45.01],[179.99,45]]]}'
    )
    assert len(read_polygon(path)) == 4


def test_a_polygon_file_with_a_bom_is_read_as_a_scenario_is(tmp_path):
    path = tmp_path / "p.geojson"
    path.write_text("\ufeff" + SQUARE, encoding="utf-8")
    assert [(p.lat, p.lon) for p in read_polygon(path)] == [(45, 7), (45, 7.01), (45.01, 7.01), (45.01, 7)]


# --- names: the option typed, or the scenario's key and file ----------------------------------


@pytest.mark.parametrize("argv", [["simulate", "--figures", ""], ["simulate", "--csv", ""], ["track", ""]])
def test_an_empty_path_is_refused_not_read_as_the_current_folder(argv, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    assert "must not be empty, got ''" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    "argv",
    [["size", "--json", "out/"], ["simulate", "--fidelity", "fast", "--csv", "out/"], [*PLAN, "--geojson", "out/"]],
    ids=["size-json", "simulate-csv", "plan-geojson"],
)
def test_an_output_file_typed_as_a_folder_is_refused_not_written_as_a_file(argv, capsys, tmp_path, monkeypatch):
    # Path("out/") is Path("out"): without the check, a file named out was written
    monkeypatch.chdir(tmp_path)
    line = refused(argv, capsys)
    assert line.endswith(": 'out/' names a folder: give a file name")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    ("argv", "option", "typed"),
    [
        (["simulate", "--scenario", "day.toml/"], "--scenario", "day.toml/"),
        (["simulate", "--drag-law", "vector", "--wind-table", "wind.csv/."], "--wind-table", "wind.csv/."),
        (
            ["plan", "--target-at", "45", "7", "--heading", "30", "--drag-law", "vector", "--wind-table", "wind.csv/"],
            "--wind-table",
            "wind.csv/",
        ),
    ],
    ids=["simulate-scenario", "simulate-wind-table", "plan-wind-table"],
)
def test_an_input_file_typed_as_a_folder_is_refused_not_read_as_the_file(
    argv, option, typed, capsys, tmp_path, monkeypatch
):
    # measured before: 'day.toml/' and 'wind.csv/.' read as day.toml and wind.csv, as Path drops what names a folder
    monkeypatch.chdir(tmp_path)
    (tmp_path / "day.toml").write_text('name = "day"\n')
    (tmp_path / "wind.csv").write_text("altitude,wind_x,wind_z\n0,5,0\n6000,5,0\n")
    assert (
        refused([*argv, "--fidelity", "fast"], capsys)
        == f"paratrooper: error: {option}: '{typed}' names a folder, expected a file"
    )


def test_a_library_input_named_as_a_folder_is_refused(tmp_path):
    from paratrooper.errors import ParameterError
    from paratrooper.scenario.file import load_jump

    (tmp_path / "day.toml").write_text('name = "day"\n')
    with pytest.raises(ParameterError, match=r"names a folder, expected a file$"):
        load_jump(f"{tmp_path}/day.toml/")


def test_a_folder_typed_with_a_slash_is_still_a_folder_for_an_input(capsys, tmp_path, monkeypatch):
    # the same trailing slash on an option that takes a folder is what the user meant
    monkeypatch.chdir(tmp_path)
    assert main(["simulate", "--fidelity", "fast", "--figures", "figs/"]) == 0
    assert sorted(p.suffix for p in (tmp_path / "figs").iterdir())[:1] == [".png"]


@pytest.mark.parametrize(
    ("body", "message"),
    [
        ('altitude = "4000"\n', "altitude in {path}: must be a finite number > 0 and <= 50000 [m], got '4000'"),
        ("[numerics]\nmax_iter = 10.5\n", "numerics.max_iter in {path}: must be a whole number from 1 to 100000"),
        ('wind_table = "gone.csv"\n', "wind_table in {path}: file "),
        ("deploy_time = false\n", "deploy_time in {path}: give a deploy trigger"),
    ],
    ids=["altitude", "numerics", "wind-table", "trigger"],
)
def test_a_scenarios_bad_value_is_named_by_its_key_and_file(body, message, tmp_path, capsys, no_solve):
    path, line = scenario_refused(tmp_path, capsys, body)
    assert line.startswith("paratrooper: error: " + message.format(path=path))


def test_a_typed_option_over_a_scenarios_value_is_named_by_the_option(tmp_path, capsys, no_solve):
    path, line = scenario_refused(tmp_path, capsys, "altitude = 4000.0\n", "--altitude", "-1")
    assert line.startswith("paratrooper: error: --altitude: must be a finite number > 0")


def test_a_short_duration_is_the_durations_error_not_the_default_pulls(capsys, no_solve):
    line = refused(["simulate", "--duration", "30"], capsys)
    assert line == (
        "paratrooper: error: --duration: 30 leaves the --deploy-time out of range (must be before the end of the "
        "simulation (duration = 30 s), got 60 s): give --deploy-time too"
    )


def test_a_plans_high_ground_is_the_grounds_error_not_the_default_exits(capsys):
    line = refused([*PLAN, "--ground-elevation", "4999"], capsys)
    assert line.startswith("paratrooper: error: --ground-elevation: 4999 leaves the --altitude out of range (")


@pytest.mark.parametrize(
    ("column", "cells", "shown"), [("altitude", '"0", "6000"', "'0'"), ("wind_x", "true, false", "True")]
)
def test_an_inline_tables_cell_must_be_a_number_as_any_key(column, cells, shown, tmp_path, capsys, no_solve):
    columns = {"altitude": "0, 6000", "wind_x": "1, 2", "wind_z": "0, 0", column: cells}
    path, line = scenario_refused(
        tmp_path, capsys, 'drag_law = "vector"\n[wind_table]\n' + "".join(f"{k} = [{v}]\n" for k, v in columns.items())
    )
    assert line == f"paratrooper: error: wind_table in {path}: column {column!r} must hold numbers only, got {shown}"


@pytest.mark.parametrize("command", ["track", "fit"])
def test_a_log_given_twice_is_refused_with_both_places(command, capsys, tmp_path):
    log = tmp_path / "jump.CSV"
    log.write_text("time,hMSL\n")  # refused before it is read
    again = tmp_path / "." / "jump.CSV"
    line = refused([command, str(log), str(again)], capsys)
    assert line == f"paratrooper: error: LOG 2: {str(again)!r} is LOG 1 again ({str(log)!r}): give each log once"


@pytest.mark.parametrize("command", ["track", "fit"])
def test_a_folder_and_a_log_in_it_are_refused_naming_the_folder_typed(command, capsys, tmp_path):
    folder = tmp_path / "24-08-04"
    folder.mkdir()
    log = folder / "TRACK.CSV"
    log.write_text("time,hMSL\n")  # refused before it is read
    line = refused([command, str(folder), str(log)], capsys)
    assert line == (
        f"paratrooper: error: LOG 2: {str(log)!r} is LOG 1 again ({str(log)!r}, in the folder {str(folder)!r}): "
        "give each log once"
    )


def test_track_reads_the_logs_in_a_folder_as_fit_does(capsys, tmp_path):
    folder = tmp_path / "logs"
    (folder / "a").mkdir(parents=True)
    (folder / "a" / "TRACK.CSV").write_text("time,hMSL\n")
    (folder / "a" / "SENSOR.CSV").write_text("")
    # the one log in the folder is read (and refused for want of fixes): the folder is not refused as a folder
    line = refused(["track", str(folder)], capsys)
    assert str(folder / "a" / "TRACK.CSV") in line
    assert "is a folder" not in line


@pytest.mark.parametrize("command", ["track", "fit"])
def test_a_copy_of_a_log_under_another_name_is_refused(command, capsys, tmp_path):
    # fit counted the copy as a second jump: a drag spread of 0.0 % from one jump
    log, copy = tmp_path / "J3.CSV", tmp_path / "J3copy.CSV"
    log.write_text("time,hMSL\n1,2\n")
    copy.write_bytes(log.read_bytes())
    line = refused([command, str(log), str(copy)], capsys)
    assert line == (
        f"paratrooper: error: LOG 2: {str(copy)!r} holds the same bytes as LOG 1 ({str(log)!r}), a copy of the "
        "same jump: give each log once"
    )


def test_logs_of_other_sizes_are_not_read_to_be_compared(tmp_path, monkeypatch):
    # the copy check read every log's bytes, and the reader read them again: only logs of one size can be copies
    import builtins

    from paratrooper.cli.log_options import check_distinct

    logs = [tmp_path / "A.CSV", tmp_path / "B.CSV", tmp_path / "C.CSV"]
    for log, text in zip(logs, ["time,hMSL\n1,2\n", "time,hMSL\n1,20\n", "time,hMSL\n1,30\n"], strict=True):
        log.write_text(text)
    opened: list[str] = []
    real_open = builtins.open

    def counting_open(file, *args, **kwargs):
        opened.append(str(file))
        return real_open(file, *args, **kwargs)

    monkeypatch.setattr(builtins, "open", counting_open)
    assert check_distinct(logs) == logs
    assert opened == [str(logs[1]), str(logs[2])]


def test_a_log_re_saved_with_other_bytes_is_the_same_jump_to_fit(capsys, tmp_path):
    # CRLF line ends: other bytes, the same fixes; fit counted them as two jumps, with a drag spread of 0 %
    log = Path(__file__).parent / "data" / "skyderby-loen-jump.CSV"
    crlf = tmp_path / "loen-crlf.CSV"
    crlf.write_bytes(log.read_bytes().replace(b"\n", b"\r\n"))
    line = refused(["fit", str(log), str(crlf)], capsys)
    assert line == (
        f"paratrooper: error: LOG 2: {str(crlf)!r} holds the same fixes as LOG 1 ({str(log)!r}), the same jump: "
        "give each log once"
    )


def test_size_announces_its_json(tmp_path, capsys):
    assert main(["size", "--json", str(tmp_path / "s.json")]) == 0
    assert capsys.readouterr().out.splitlines()[-1] == f"wrote {tmp_path / 's.json'}"


def test_a_missing_gekko_is_one_line_not_a_traceback_of_the_report(subprocess_env):
    code = "import sys; sys.modules['gekko'] = None; from paratrooper.cli.main import main; sys.exit(main(['size']))"
    proc = subprocess.run([sys.executable, "-c", code], env=subprocess_env, capture_output=True, text=True, timeout=60)
    assert proc.returncode == 1
    assert "Traceback" not in proc.stderr
    assert proc.stderr.startswith("paratrooper: internal error: ModuleNotFoundError: ")


def test_a_heading_programme_named_by_an_empty_string_is_refused(capsys, no_solve):
    line = refused(["simulate", "--canopy", "mc6", "--heading-programme", ""], capsys)
    assert line == "paratrooper: error: --heading-programme: must be a heading [degrees] or a CSV file's name, got ''"


def test_a_heading_programme_file_with_a_bom_is_read_as_a_wind_table_is(tmp_path):
    from paratrooper.cli.main import build_parser
    from paratrooper.cli.options import jump_from_args

    path = tmp_path / "p.csv"
    path.write_text("\ufefft,heading\n0,0\n10,90\n", encoding="utf-8")
    args = build_parser().parse_args(["simulate", "--canopy", "mc6", "--heading-programme", str(path)])
    assert jump_from_args(args).canopy.heading_programme == ((0.0, 0.0), (10.0, 90.0))


# --- integers beyond what TOML and a float hold ---------------------------------------------------

BIG = "9" * 400  # beyond a float: float(int) overflowed inside a number's check
HUGE = "9" * 5000  # beyond Python's 4300-digit cap on int(): tomllib and json raised a bare ValueError


@pytest.mark.parametrize(
    ("body", "key"),
    [
        (f"mass = {BIG}\n", "mass: "),
        (
            f"[uncertainty]\nmass = {{ distribution = 'choice', values = [80, {2**63}] }}\n",
            "uncertainty.mass.values[1]: ",
        ),
        (f"mass = {HUGE}\n", ""),
    ],
    ids=["key", "nested", "thousands-of-digits"],
)
def test_an_integer_beyond_tomls_64_bits_is_the_files_error(body, key, tmp_path, capsys, no_solve):
    path = tmp_path / "s.toml"
    path.write_text(body)
    line = refused(["dispersion", "--samples", "2", "--seed", "1", "--scenario", str(path)], capsys)
    assert line == (
        f"paratrooper: error: --scenario: {str(path)!r} is not valid TOML: {key}an integer outside TOML's 64-bit "
        "range (-2^63 to 2^63-1); write a float such as 1e30 if that was meant"
    )


def test_the_largest_64_bit_integer_is_still_an_integer(tmp_path):
    from paratrooper.scenario.file import read_scenario

    path = tmp_path / "s.toml"
    path.write_text(f"a = {2**63 - 1}\nb = {-(2**63)}\n")
    assert read_scenario(path) == {"a": 2**63 - 1, "b": -(2**63)}


def test_a_groups_file_with_a_huge_integer_names_the_groups_file(tmp_path, capsys, no_solve):
    path = tmp_path / "g.toml"
    path.write_text(f'[[groups]]\nname = "a"\nkind = "belly"\njumpers = 1\nopening_altitude = {HUGE}\n')
    line = refused(["plan", "--target-at", "45", "7", "--heading", "3", "--groups", str(path)], capsys)
    assert line.startswith(f"paratrooper: error: --groups: {str(path)!r} is not valid TOML: an integer outside ")


@pytest.mark.parametrize("digits", [BIG, HUGE], ids=["beyond-a-float", "thousands-of-digits"])
def test_a_polygons_huge_integer_is_a_longitude_out_of_range(digits, tmp_path):
    path = tmp_path / "p.geojson"
    path.write_text(SQUARE.replace("[7.01,45.01]", f"[{digits},45.01]"))
    with pytest.raises(ParameterError, match=r"^--dz-polygon position 2 longitude: must be a longitude .* got inf$"):
        read_polygon(path, "--dz-polygon")


# --- a plan's exit height: said as a height above the ground -----------------------------------------


@pytest.mark.parametrize(
    ("typed", "message"),
    [
        (
            ["--exit-height", "50000", "--ground-elevation", "1000"],
            "> 0 and <= 49000 [m] above the ground (at 1000 m; ",
        ),
        (["--exit-height", "-1"], "> 0 [m] above the ground, got -1"),
    ],
    ids=["over-the-top", "below-the-ground"],
)
def test_a_plans_exit_height_is_refused_in_heights_above_the_ground(typed, message, capsys, no_solve):
    # it said "must be ... > 1000 and <= 50000 [m], got 51000.0" of a typed 50000
    line = refused(["plan", "--target-at", "45", "7", "--heading", "3", *typed], capsys)
    assert line.startswith(f"paratrooper: error: --exit-height: must be a finite number {message}")


def test_a_pull_above_the_default_exit_is_checked_against_the_exit_height_given(capsys):
    # exit 7000 m above sea level: the pull at 6000 m was refused against the report's 5000-m exit
    argv = ["plan", "--quiet", "--target-at", "45", "7", "--heading", "3", "--ground-elevation", "4000"]
    assert main([*argv, "--exit-height", "3000", "--deploy-altitude", "6000"]) == 0
    assert "exit 3000 m above the ground" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("argv", "typed", "allowed"),
    [
        (["dispersion", "--vary", "mass=normal:80:1", "--figure"], ".", ".png, .svg or .pdf"),
        (["plan", "--target-at", "45", "7", "--heading", "3", "--map"], "/tmp/map.txt", ".html or .htm"),
    ],
    ids=["figure-folder", "map-in-a-folder"],
)
def test_a_file_refused_by_its_suffix_is_named_as_typed(argv, typed, allowed, capsys, no_solve):
    # the name alone was shown: '.' was "got ''" (a device takes any name: /dev/null)
    line = refused([*argv, typed], capsys)
    assert line == f"paratrooper: error: {argv[-1]}: must end in {allowed}, got {typed!r}"


# --- a drop zone beside its target ---------------------------------------------------------------


def test_a_drop_zone_polygon_written_lat_lon_is_refused_with_its_distance(tmp_path, capsys, no_solve):
    # the square about the target written [lat, lon]: thousands of km away, every probability 0, no word said
    from geographiclib.geodesic import Geodesic

    path = tmp_path / "p.geojson"
    path.write_text('{"type":"Polygon","coordinates":[[[45,7],[45.01,7],[45.01,7.01],[45,7.01],[45,7]]]}')
    line = refused([*PLAN, *SEEDED, *VARY, "--dz-polygon", str(path)], capsys)
    head = "paratrooper: error: --dz-polygon: the target 45, 7 is outside the drop zone ("
    assert line.startswith(head)
    assert line.endswith(
        " km from its nearest edge): give a polygon that holds the target (GeoJSON positions are [longitude, latitude])"
    )
    km = float(line[len(head) :].split(" km")[0])
    # its nearest corner, by geographiclib; the square's edges are 1.1 km long, the km printed to the unit
    corner = Geodesic.WGS84.Inverse(45.0, 7.0, 7.0, 45.0)["s12"] / 1000
    assert abs(km - corner) <= 2.0


def test_a_drop_zone_polygon_beside_the_target_is_refused_in_metres(tmp_path, capsys, no_solve):
    # its nearest corner 0.001 degrees north and east: 111.1 m north and 78.8 m east at 45 degrees, 136 m
    path = tmp_path / "p.geojson"
    path.write_text(
        '{"type":"Polygon","coordinates":[[[7.001,45.001],[7.01,45.001],[7.01,45.01],[7.001,45.01],[7.001,45.001]]]}'
    )
    line = refused([*PLAN, *SEEDED, *VARY, "--dz-polygon", str(path)], capsys)
    assert line.startswith("paratrooper: error: --dz-polygon: the target 45, 7 is outside the drop zone (136 m from ")


def test_the_libraries_plans_refuse_a_drop_zone_beside_the_target():
    from paratrooper.io.geo import GeoPoint
    from paratrooper.planning.plan import plan_drop
    from paratrooper.scenario.jump import REPORT_JUMP

    zone = DropZone(polygon=(GeoPoint(46.0, 7.0), GeoPoint(46.0, 7.01), GeoPoint(46.01, 7.01)))
    with pytest.raises(ParameterError, match=r"^dz_polygon: the target 45, 7 is outside the drop zone \(111 km "):
        plan_drop(REPORT_JUMP, GeoPoint(45.0, 7.0), 30.0, drop_zone=zone)


def test_a_target_on_the_polygons_corner_is_in_the_drop_zone(tmp_path):
    zone = DropZone(polygon=read_polygon(_square(tmp_path)))
    from paratrooper.io.geo import GeoPoint

    zone.check_holds(GeoPoint(45.0, 7.0))  # the boundary counts as in it, as a circle's does


def _square(tmp_path):
    path = tmp_path / "p.geojson"
    path.write_text(SQUARE)
    return path


# --- an atmosphere table under lumped drag: named by the table given ---------------------------------

TABLE = "altitude,temperature,pressure,density\n0,288.15,101325,1.225\n11000,216.65,22632,0.3639\n"
LUMPED = "an atmosphere table applies to drag given as areas (freefall_drag_area, canopy_diameter); lumped coefficients"


def test_an_atmosphere_table_under_lumped_drag_names_the_table_typed(tmp_path, capsys, no_solve):
    # it named --atmosphere, which the user never typed
    path = tmp_path / "a.csv"
    path.write_text(TABLE)
    line = refused(["simulate", "--atmosphere-table", str(path)], capsys)
    assert line.startswith(f"paratrooper: error: --atmosphere-table: {LUMPED}")


def test_a_scenarios_atmosphere_table_under_lumped_drag_names_its_key_and_file(tmp_path, capsys, no_solve):
    (tmp_path / "a.csv").write_text(TABLE)
    path, line = scenario_refused(tmp_path, capsys, 'atmosphere_table = "a.csv"\n')
    assert line.startswith(f"paratrooper: error: atmosphere_table in {path}: {LUMPED}")


def test_a_dispersion_of_one_landing_says_its_spread_is_no_estimate(capsys):
    # it printed "1-sigma ellipse: semi-axes 0.0 m x 0.0 m" and "std 0.000" as if the landing were certain
    assert main(["dispersion", "--quiet", "--samples", "1", "--seed", "1", "--vary", "mass=normal:80:5"]) == 0
    out = capsys.readouterr().out.splitlines()
    warning = "warning: one landed sample: a spread needs two or more, so the ellipses, CEPs and standard deviations"
    assert [line for line in out if line.startswith("warning:")] == [warning + " below are 0 by default, not estimates"]


def test_a_dispersion_of_two_landings_gives_its_spread_without_that_warning(capsys):
    assert main(["dispersion", "--quiet", "--samples", "2", "--seed", "1", "--vary", "mass=normal:80:5"]) == 0
    assert "warning:" not in capsys.readouterr().out


def test_simulate_warns_of_an_impact_before_the_canopy_opened_as_dispersion_does(capsys):
    # a pull after the ground: the 62.8-m/s touchdown was printed as a landing; dispersion called it "no canopy"
    # the outputs written, and 1: the answer is an impact, not a landing
    assert main(["simulate", "--fidelity", "fast", "--deploy-time", "10000", "--duration", "ground"]) == 1
    warnings = [line for line in capsys.readouterr().out.splitlines() if line.startswith("warning:")]
    assert len(warnings) == 1
    speed = float(warnings[0].removeprefix("warning: at the ground at ").split(" m/s")[0])
    # the report's free fall reaches its terminal speed sqrt(m g / c) = sqrt(80 * 9.81 / 0.2) = 62.6 m/s down,
    # beside the aircraft's 50 m/s along the track decayed to a few m/s
    assert 62.6 <= speed <= 63.0
    assert warnings[0].endswith(" m/s before the canopy opened")


@pytest.mark.parametrize(
    "every",
    [
        "0.0000001s",  # under a timedelta's microsecond: a step of 0, and a division by it
        "0.5s",  # the times are written to the second: two alike
        "99999999999999999999h",  # beyond a timedelta: an OverflowError
    ],
)
def test_a_sweeps_step_is_refused_outside_what_its_times_can_hold(every):
    from paratrooper.weather.use import sweep_times

    with pytest.raises(ParameterError, match=r"^every: must be a duration from 1 s to 999999999 d, such as 1h, "):
        sweep_times("2022-10-14T12:00Z", "2022-10-14T13:00Z", every)


def test_a_sweeps_step_of_a_second_or_of_the_longest_timedelta_is_taken():
    from paratrooper.weather.use import sweep_times

    assert sweep_times("2022-10-14T12:00Z", "2022-10-14T12:00:02Z", "1s") == [
        "2022-10-14T12:00:00Z",
        "2022-10-14T12:00:01Z",
        "2022-10-14T12:00:02Z",
    ]
    assert sweep_times("2022-10-14T12:00Z", "2022-10-14T12:00Z", "999999999d") == ["2022-10-14T12:00:00Z"]


def test_show_without_a_window_is_refused_before_the_solve(capsys, no_solve, monkeypatch):
    # on a machine with no display matplotlib falls back to Agg: the figures were silently never shown
    monkeypatch.setenv("MPLBACKEND", "Agg")
    line = refused(["simulate", "--show"], capsys)
    assert line == (
        "paratrooper: error: --show: matplotlib has no window to show the figures in (its backend is 'agg': no "
        "display); write them with --figures DIR, or set MPLBACKEND to an interactive backend"
    )


def test_a_plan_without_a_drop_zone_is_planned_at_the_centre_of_its_scenarios_uncertainty(tmp_path, capsys):
    # planned on the scenario's base wind (0 m/s) its release point was 487 m from the one a drop zone gave
    import json

    common = 'drag_law = "vector"\nduration = inf\n'
    uncertain, centred = tmp_path / "u.toml", tmp_path / "c.toml"
    uncertain.write_text(common + '[uncertainty]\nwind_x = "normal:2:1"\nwind_z = "normal:0:2"\n')
    centred.write_text(common + "wind_x = 2.0\nwind_z = 0.0\n")
    plan = ["plan", "--fidelity", "fast", "--quiet", "--target-at", "45", "7", "--heading", "0"]
    carps = []
    for scenario in (uncertain, centred):
        out = tmp_path / f"{scenario.stem}.json"
        assert main([*plan, "--scenario", str(scenario), "--json", str(out)]) == 0
        carps.append(json.loads(out.read_text())["carp"])
    capsys.readouterr()
    assert carps[0] == carps[1]


@pytest.mark.parametrize(
    ("argv", "atmosphere"),
    [(["--atmosphere", "isa"], "isa"), (["--atmosphere-table", "atm.csv"], "table")],
)
def test_a_constant_density_under_another_atmosphere_is_refused(argv, atmosphere, tmp_path, capsys, monkeypatch):
    # exit 0 with the numbers of no --air-density at all
    monkeypatch.chdir(tmp_path)
    (tmp_path / "atm.csv").write_text(
        "altitude,temperature,pressure,density\n0,288.15,101325,1.225\n6000,249.15,47181,0.6597\n"
    )
    line = refused(["simulate", "--freefall-drag-area", "0.5", "--air-density", "1.0", *argv], capsys)
    assert line == (
        f"paratrooper: error: --air-density: is the constant atmosphere's, and the jump's is {atmosphere!r}: "
        "it changes nothing in this jump"
    )


LUMPED_DENSITY = (
    "applies to drag given as areas (freefall_drag_area, canopy_diameter), and the jump's lumped coefficients "
    "already include the air density"
)


def test_a_density_varied_beside_lumped_drag_is_refused(capsys):
    # every sample's row was the same, CEP 0.0 m: c = ½ρC_D·S holds its density already
    argv = ["dispersion", "--samples", "3", "--seed", "2", "--quiet", "--drag-law", "vector"]
    line = refused([*argv, "--vary", "air-density=normal:1.2:0.1"], capsys)
    assert line == (
        f"paratrooper: error: --vary air-density=normal:1.2:0.1: varies air_density, which {LUMPED_DENSITY}: "
        "it changes nothing in this jump"
    )


def test_a_density_typed_beside_lumped_drag_is_refused(capsys):
    line = refused(["simulate", "--air-density", "1.1"], capsys)
    assert line == f"paratrooper: error: --air-density: {LUMPED_DENSITY}: it changes nothing in this jump"


def test_a_scenarios_constant_density_under_the_standard_atmosphere_is_refused(tmp_path, capsys):
    path, line = scenario_refused(
        tmp_path, capsys, 'atmosphere = "isa"\nair_density = 1.0\nfreefall_drag_area = 0.5\ndrag_freefall = false\n'
    )
    assert line.startswith(f"paratrooper: error: air_density in {path}: is the constant atmosphere's")


def test_a_scenarios_ground_under_the_default_exit_is_the_grounds_error_in_its_file(tmp_path, capsys):
    # "--altitude: must be ... > 5000", an option never typed
    path, line = scenario_refused(tmp_path, capsys, "ground_elevation = 5000.0\n")
    assert line == (
        f"paratrooper: error: ground_elevation in {path}: 5000 leaves the altitude out of range (must be a finite "
        "number > 5000 and <= 50000 [m], got 5000.0): give altitude too"
    )


@pytest.mark.parametrize(
    ("argv", "line"),
    [
        # "--altitude: ... below the opening height of the deploy trigger": for a time trigger, typed
        (
            ["--deploy-time", "100"],
            "--deploy-time: the canopy did not open before landing: the pull at 100 s comes after the landing, ",
        ),
        # an instant opening at the ground was planned, with a warning of a 62.6-m/s landing
        (
            ["--deploy-altitude", "1e-300"],
            "--deploy-altitude: the canopy opens too low to land under: landed at 62.6 m/s downward",
        ),
    ],
)
def test_a_plan_whose_canopy_does_not_open_in_time_names_the_trigger(argv, line, capsys):
    got = refused(["plan", "--fidelity", "fast", "--quiet", "--target-at", "45", "7", "--heading", "0", *argv], capsys)
    assert got.startswith("paratrooper: error: " + line), got


@pytest.mark.parametrize(
    ("lat", "said"),
    [
        # accepted at 89.19°, where --exit 89.19 is refused
        ("88.0", "the release point, at latitude 89.189002, is nearer the pole than 89°"),
        # "--target: ... a target at a pole" for a target at 88.9°, typed as --target-at
        ("88.9", "no release point converged: it would lie at or past the pole"),
    ],
)
def test_a_release_point_nearer_the_pole_than_an_exit_may_be_is_refused(lat, said, capsys):
    argv = ["plan", "--fidelity", "fast", "--quiet", "--drag-law", "vector", "--wind-x", "-60", "--heading", "0"]
    argv += ["--target-at", lat, "0", "--canopy-diameter", "10", "--canopy-cd", "0.8", "--deploy-time", "1"]
    line = refused([*argv, "--altitude", "10000"], capsys)
    assert line.startswith("paratrooper: error: --target-at: " + said), line


def test_a_release_point_just_past_the_limit_is_printed_past_it(capsys):
    # measured before: "at latitude -89.0000, is nearer the pole than 89°", the limit itself at four decimals
    argv = ["plan", "--fidelity", "fast", "--quiet", "--heading", "90", "--altitude", "1500"]
    argv += ["--deploy-altitude", "800", "--drag-law", "vector", "--wind-x", "3", "--target-at", "-89", "180"]
    line = refused(argv, capsys)
    latitude = float(line.split("at latitude ")[1].split(",")[0])
    assert abs(latitude) > 89.0, line


def test_a_figures_folder_of_dash_is_refused_not_made(tmp_path, capsys, monkeypatch):
    # everywhere else '-' is the standard output; --figures - made a folder named '-'
    monkeypatch.chdir(tmp_path)
    line = refused(["simulate", "--figures", "-"], capsys)
    assert (
        line == "paratrooper: error: --figures: is a folder for the files; '-' (the standard output) cannot hold them"
    )
    assert list(tmp_path.iterdir()) == []


def test_a_map_named_by_its_suffix_alone_asks_for_a_name(capsys):
    line = refused([*PLAN, "--map", ".html"], capsys)
    assert line == "paratrooper: error: --map: needs a file name before .html or .htm, got '.html'"


def test_a_scenarios_groups_that_are_no_tables_are_named_in_the_file(tmp_path, capsys):
    path = tmp_path / "u.toml"
    path.write_text("groups = 3\n")
    line = refused(["plan", "--scenario", str(path), "--target-at", "45", "7", "--heading", "0"], capsys)
    assert line == f"paratrooper: error: groups in {path}: needs [[groups]] tables"


@pytest.mark.parametrize(
    ("argv", "name"), [(["--duration", "-1"], "--duration"), (["--scenario", "d.toml"], "duration in d.toml")]
)
def test_the_durations_range_names_its_word(argv, name, tmp_path, capsys, monkeypatch):
    # the word is taken in a file too (a result's JSON writes it), and inf in a TOML file
    monkeypatch.chdir(tmp_path)
    (tmp_path / "d.toml").write_text("duration = -1\n")
    line = refused(["simulate", *argv], capsys)
    assert line.startswith(
        f"paratrooper: error: {name}: must be a finite number > 0 and <= 20000 [s], or 'ground' (in a TOML file also inf)"
    )


def test_a_heading_of_minus_zero_is_north():
    from paratrooper.validation import check_heading

    assert str(check_heading("heading", -0.0)) == "0.0"


def test_logs_of_one_name_are_told_apart_by_their_folders():
    from paratrooper.io.files import distinct_names

    paths = ["a/24-08-03/TRACK.CSV", "a/24-08-04/TRACK.CSV", "a/skyderby.CSV", "b/x/J3.CSV", "c/x/J3.CSV"]
    assert distinct_names(paths) == [
        "24-08-03/TRACK.CSV",
        "24-08-04/TRACK.CSV",
        "skyderby.CSV",
        "b/x/J3.CSV",
        "c/x/J3.CSV",
    ]


def test_a_log_named_once_per_jump_is_one_log_by_its_name():
    # measured before: a log of two jumps was shown as '//work/.../two_jumps.csv', its whole path, twice
    from paratrooper.io.files import distinct_names

    assert distinct_names(["/data/day/two_jumps.csv"] * 2) == ["two_jumps.csv"] * 2
    assert distinct_names(["/a/TRACK.CSV", "/b/TRACK.CSV", "/a/TRACK.CSV"]) == [
        "a/TRACK.CSV",
        "b/TRACK.CSV",
        "a/TRACK.CSV",
    ]
    assert distinct_names(["/TRACK.CSV", "/a/TRACK.CSV"]) == ["/TRACK.CSV", "a/TRACK.CSV"]


def test_a_toml_date_for_a_number_is_shown_as_the_file_writes_it(tmp_path, capsys):
    path, line = scenario_refused(tmp_path, capsys, "mass = 1979-05-27\n")
    assert line.endswith(", got 1979-05-27")


@pytest.mark.parametrize(
    "vary",
    [["--vary", "wind-x=normal:0:3"], ["--vary", "wind-speed=normal:5:1", "--vary", "wind-direction=normal:270:10"]],
)
def test_a_plans_varied_wind_over_its_scenarios_table_is_refused(vary, capsys):
    # the sounding's 4-20 m/s winds were dropped from the nominal and the samples: a drift of 0.0 m
    windy = Path(__file__).resolve().parents[1] / "examples" / "windy.toml"
    argv = ["plan", "--fidelity", "fast", "--target-at", "45", "7", "--scenario", str(windy), *vary]
    line = refused([*argv, "--dz-radius", "500", "--samples", "4"], capsys)
    name = vary[1].split("=")[0]
    assert line.startswith(
        f"paratrooper: error: --vary {vary[1]}: {name} replaces the jump's wind table (the scenario)"
    )


@pytest.mark.parametrize(
    "argv",
    [
        ["simulate", "--fidelity", "fast", "--output-step", "0.1"],
        # a dispersion's default fidelity is fast: its CSV was byte for byte the one without
        ["dispersion", "--drag-law", "vector", "--vary", "wind-x=normal:0:1", "--samples", "2", "--output-step", "0.1"],
    ],
)
def test_an_output_step_under_the_fast_fidelity_is_refused_as_changing_nothing(argv, capsys):
    line = refused(argv, capsys)
    assert line.startswith("paratrooper: error: --output-step: spaces the output samples, and the 'fast' fidelity")


def test_a_stick_whose_exits_reach_nearer_the_pole_than_an_exit_may_be_is_refused(capsys):
    # 200 jumpers 10 s apart at 150 m/s from 89°: the exits crossed the pole, the last landing upwind
    argv = ["plan", "--fidelity", "fast", "--quiet", "--target-at", "89", "0", "--heading", "0", "--drag-law", "vector"]
    line = refused([*argv, "--jumpers", "200", "--exit-interval", "10", "--aircraft-speed", "150"], capsys)
    assert line.startswith("paratrooper: error: --jumpers: jumper ")
    assert "is nearer the pole than 89°, where a true track has no meaning" in line


@pytest.mark.parametrize(
    "argv",
    [
        ["simulate", "--canopy", "mc6", "--added-mass", "500", "--duration", "ground"],
        ["plan", "--target-at", "45", "7", "--heading", "0", "--canopy", "mc6", "--added-mass", "500"],
    ],
)
def test_an_added_mass_for_a_gliding_canopy_is_refused(argv, capsys):
    # it was dropped: the landing to the centimetre that of no --added-mass, and the JSON said 0.0
    line = refused(argv, capsys)
    assert line == (
        "paratrooper: error: --added-mass: a gliding canopy takes none (its polar is measured with it): got 500.0"
    )


def test_a_scenarios_added_mass_beside_its_gliding_canopy_is_refused(tmp_path, capsys):
    scenario, line = scenario_refused(
        tmp_path, capsys, 'drag_law = "vector"\ndrag_open = false\nadded_mass = 5.0\n[glide_canopy]\npreset = "mc6"\n'
    )
    assert line == (
        f"paratrooper: error: added_mass in {scenario}: a gliding canopy takes none (its polar is measured with it): "
        "got 5.0"
    )


def test_a_fill_time_given_twice_in_one_scenario_is_refused(tmp_path, capsys):
    # the table's 2.0 was dropped, and the canopy filled in 5 s
    scenario = tmp_path / "g.toml"
    scenario.write_text(
        'drag_law = "vector"\ndrag_open = false\nfill_time = 5.0\n[glide_canopy]\npreset = "mc6"\nfill_time = 2.0\n'
    )
    line = refused(["simulate", "--scenario", str(scenario)], capsys)
    assert line == (
        f"paratrooper: error: fill_time in {scenario}: is given twice, as fill_time = 5.0 and "
        "glide_canopy.fill_time = 2.0: give one"
    )


@pytest.mark.parametrize("added", ["0", pytest.param("5", marks=pytest.mark.slow)])
def test_a_round_presets_added_mass_is_the_one_typed(added, capsys):
    # --canopy t10 --added-mass 0 flew the preset's 'auto' added mass, without a word
    import json

    base = ["simulate", "--canopy", "t10", "--duration", "ground", "--fidelity", "fast", "--json", "-"]
    assert main([*base, "--added-mass", added]) == 0
    typed = json.loads(capsys.readouterr().out)
    assert main(base) == 0
    auto = json.loads(capsys.readouterr().out)
    assert typed["parameters"]["added_mass"] == float(added)
    assert typed["opening"]["peak_force"] != auto["opening"]["peak_force"]


@pytest.mark.parametrize("option", ["--json", "--figures"])
def test_an_output_inside_a_file_is_said_to_be_inside_no_folder(option, tmp_path, capsys, monkeypatch):
    # "folder 'afile' does not exist", of a file that exists
    monkeypatch.chdir(tmp_path)
    (tmp_path / "afile").write_text("")
    line = refused(["simulate", option, "afile/out"], capsys)
    assert line == f"paratrooper: error: {option}: 'afile' is not a folder"


def test_a_typed_fill_time_overrides_the_scenarios_gliding_canopys(tmp_path, capsys):
    # refused as "given twice": an option overrides its scenario's key, the canopy's table included
    import json

    scenario = tmp_path / "g.toml"
    scenario.write_text(
        'drag_law = "vector"\ndrag_open = false\ndeploy_time = false\ndeploy_altitude = 1000.0\n'
        '[glide_canopy]\npreset = "ram-air"\nfill_time = 3.0\n'
    )
    argv = ["simulate", "--scenario", str(scenario), "--fill-time", "2.5", "--fidelity", "fast", "--json", "-"]
    assert main(argv) == 0
    assert json.loads(capsys.readouterr().out)["opening"]["fill_time"] == 2.5


@pytest.mark.slow
def test_a_round_presets_own_auto_fill_time_may_be_typed(capsys):
    # "--fill-time: 'auto' needs the canopy size", of a preset that has one: its own default
    import json

    assert main(["simulate", "--canopy", "t10", "--fill-time", "auto", "--duration", "ground", "--json", "-"]) == 0
    typed = json.loads(capsys.readouterr().out)
    assert main(["simulate", "--canopy", "t10", "--duration", "ground", "--json", "-"]) == 0
    assert typed["opening"] == json.loads(capsys.readouterr().out)["opening"]


@pytest.mark.parametrize("option", ["--canopy-diameter", "--canopy-cd"])
def test_one_size_option_beside_a_preset_is_refused_as_both_are(option, capsys):
    # "--canopy-cd: ... go together: give both", and both were then refused
    line = refused(["simulate", "--canopy", "t10", option, "0.6"], capsys)
    assert line == f"paratrooper: error: {option}: gives the canopy's drag, which --canopy t10 sets: give one of them"


def test_a_scenarios_gliding_canopy_flies_the_vector_law_as_canopy_does(tmp_path, capsys):
    # refused as "--drag-law: a gliding canopy needs the 'vector' law", of a --drag-law nobody typed
    import json

    scenario = tmp_path / "g.toml"
    scenario.write_text('deploy_time = false\ndeploy_altitude = 1000.0\n[glide_canopy]\npreset = "ram-air"\n')
    assert main(["simulate", "--scenario", str(scenario), "--fidelity", "fast", "--json", "-"]) == 0
    assert json.loads(capsys.readouterr().out)["parameters"]["drag_law"] == "vector"


@pytest.mark.parametrize(
    "command",
    [["simulate"], ["dispersion", "--samples", "2"], ["guide", "--target", "0", "0"]],
    ids=["simulate", "dispersion", "guide"],
)
def test_a_scenarios_load_is_refused_where_one_jump_is_flown(tmp_path, capsys, no_solve, command):
    # measured before: simulate flew the file's base jump, none of the load's groups, with status 0
    path = tmp_path / "load.toml"
    path.write_text('altitude = 3000.0\n[[groups]]\nname = "a"\nkind = "belly"\njumpers = 2\n')
    line = refused([*command, "--scenario", str(path)], capsys)
    assert line == (
        f"paratrooper: error: [[groups]] in {path}: is a load of groups, which `paratrooper plan` flies; "
        "this subcommand takes one jump"
    )


@pytest.mark.parametrize(
    ("typed", "varied", "centre"),
    [
        (["--canopy-diameter", "7"], "canopy-cd=normal:0.56:0.02", ("canopy_cd", 0.56)),
        (["--canopy-cd", "0.56"], "canopy-diameter=normal:7:0.2", ("canopy_diameter", 7.0)),
    ],
    ids=["cd varied", "diameter varied"],
)
def test_one_of_a_canopys_size_varied_beside_the_other_typed_is_a_whole_canopy(typed, varied, centre):
    # measured before: "--canopy-cd: canopy_diameter and canopy_cd go together: give both", and the
    # --canopy-cd asked for was then refused beside the varied one
    from paratrooper.cli.main import build_parser
    from paratrooper.cli.options import jump_from_args

    args = build_parser().parse_args(["dispersion", *typed, "--vary", varied])
    jump = jump_from_args(args)
    assert jump.flat[centre[0]] == centre[1]


def test_a_varied_partners_centre_out_of_range_is_named_where_it_was_given(capsys, no_solve):
    line = refused(["dispersion", "--canopy-diameter", "7", "--vary", "canopy-cd=normal:5:0.02"], capsys)
    assert line == (
        "paratrooper: error: --vary canopy-cd=normal:5:0.02: its centre 5 is not allowed: "
        "must be a finite number >= 0.05 and <= 3 [-], got 5.0"
    )


def test_a_scenarios_gliding_canopy_is_checked_with_the_options_that_change_it(tmp_path):
    # measured before: the file's brake point (12 m/s) refused against the file's trim (10 m/s), although
    # --canopy-airspeed 14 made the trim the faster
    from paratrooper.cli.main import build_parser
    from paratrooper.cli.options import jump_from_args

    path = tmp_path / "gc.toml"
    path.write_text(
        "[glide_canopy]\nairspeed = 10.0\nglide_ratio = 2.5\nmax_turn_rate = 20.0\nbrakes = 0.5\n"
        "brake_airspeed = 12.0\nbrake_glide_ratio = 2.0\n"
    )
    args = build_parser().parse_args(["simulate", "--scenario", str(path), "--canopy-airspeed", "14"])
    canopy = jump_from_args(args).canopy
    assert canopy.airspeed == 14.0
    assert canopy.brake_airspeed == 12.0


@pytest.mark.parametrize(
    ("typed", "varied", "replaced"),
    [
        (["--canopy", "mc6"], "drag-open=normal:10:1", "typed --canopy"),
        (
            ["--canopy-diameter", "7", "--canopy-cd", "0.56"],
            "drag-open=normal:20:1",
            "typed --canopy-diameter and --canopy-cd",
        ),
        (["--freefall-drag-area", "0.5"], "drag-freefall=normal:0.2:0.01", "typed --freefall-drag-area"),
    ],
    ids=["a gliding canopy", "a canopy size", "a drag area"],
)
def test_a_varied_drag_that_replaces_the_drag_given_another_way_is_refused(capsys, no_solve, typed, varied, replaced):
    # measured before: the MC-6 flown as a round canopy of drag_open 10, the typed size and area dropped, exit 0
    line = refused(["dispersion", *typed, "--vary", varied, "--samples", "2"], capsys)
    name = varied.split("=")[0].replace("-", "_")
    assert line == (
        f"paratrooper: error: --vary {varied}: varies {name}, which replaces the {replaced}: give one of them"
    )


def test_the_library_refuses_a_varied_drag_that_replaces_the_jumps_own():
    from paratrooper.planning.dispersion import check_inputs
    from paratrooper.planning.uncertainty import Normal
    from paratrooper.scenario.jump import Jump

    jump = Jump(glide_canopy="mc6", drag_law="vector")
    with pytest.raises(
        ParameterError, match="^uncertainty 'drag_open': varies drag_open, which replaces the jump's glide_canopy"
    ):
        check_inputs(jump, {"drag_open": Normal(10.0, 1.0)}, None, 1, None)


@pytest.mark.parametrize("varied", ["wind_x", "wind_speed"])
def test_the_library_refuses_a_varied_wind_over_the_jumps_wind_table_by_the_weather_files_rule(varied):
    # one rule for the jump's table, a member's and the weather file's: the table's error is scale and turn
    from paratrooper.physics.wind import WindTable
    from paratrooper.planning.dispersion import check_inputs
    from paratrooper.planning.uncertainty import Normal, Uniform
    from paratrooper.scenario.jump import Jump

    table = WindTable(altitude=(0.0, 6000.0), wind_x=(2.0, 10.0), wind_z=(0.0, 3.0))
    jump = Jump(wind_table=table, drag_law="vector")
    uncertainty = {varied: Normal(3.0, 1.0)}
    heading = None
    if varied == "wind_speed":
        uncertainty["wind_direction"] = Uniform(0.0, 360.0)
        heading = 20.0
    first = min(uncertainty)
    with pytest.raises(
        ParameterError,
        match=f"^uncertainty '{first}': the jump's wind_table gives the wind: vary wind_scale and wind_turn",
    ):
        check_inputs(jump, uncertainty, heading, 1, None)


def test_a_scenarios_canopy_size_beside_its_varied_partner_is_a_whole_canopy(tmp_path):
    # measured before: "canopy_cd in s3.toml: canopy_diameter and canopy_cd go together: give both", while the
    # same with --canopy-diameter typed was taken
    from paratrooper.cli.main import build_parser
    from paratrooper.cli.options import jump_from_args

    path = tmp_path / "s3.toml"
    path.write_text('canopy_diameter = 7.0\nduration = inf\n[uncertainty]\ncanopy_cd = "normal:0.56:0.02"\n')
    jump = jump_from_args(build_parser().parse_args(["dispersion", "--scenario", str(path)]))
    assert jump.flat["canopy_cd"] == 0.56


@pytest.mark.parametrize(
    ("text", "said"),
    [
        ("t,heading,extra\n0,0,1\n", "must start with a header row t,heading (two columns)"),
        ("t,heading\n0,0\n10,90,3\n", "line 3 of 'p.csv' has 3 cells, not t,heading"),
        ("t,heading\n0,nan\n", "line 2 of 'p.csv': heading must be finite, got 'nan'"),
    ],
    ids=["a third column", "a row of three cells", "a NaN"],
)
def test_a_heading_programme_file_is_two_columns_of_numbers(tmp_path, capsys, no_solve, monkeypatch, text, said):
    # measured before: a third column dropped without a word; a NaN row refused without its line
    monkeypatch.chdir(tmp_path)
    (tmp_path / "p.csv").write_text(text)
    line = refused(["simulate", "--canopy", "mc6", "--heading-programme", "p.csv"], capsys)
    assert line.startswith("paratrooper: error: --heading-programme: ")
    assert line.endswith(said)


def test_an_unknown_scenario_key_names_the_closest_known_ones_first(tmp_path, capsys):
    # measured before: the list was cut at 400 characters, "..., wind_reference_heig...", hiding wind_x and wind_z
    path = tmp_path / "wz.toml"
    path.write_text("windz = 1.0\n")
    line = refused(["simulate", "--scenario", str(path)], capsys)
    assert f"windz in {path}: is not a jump parameter; did you mean wind_z or wind_x? known: aad_altitude," in line


def test_an_output_typed_as_a_folder_with_a_dot_leaves_the_file_of_that_name(capsys, tmp_path, monkeypatch):
    # Path("keep.csv/.") is Path("keep.csv"): measured before, the CSV was written over keep.csv
    monkeypatch.chdir(tmp_path)
    (tmp_path / "keep.csv").write_text("kept\n")
    line = refused(["simulate", "--fidelity", "fast", "--csv", "keep.csv/."], capsys)
    assert line.endswith(": 'keep.csv/.' names a folder: give a file name")
    assert (tmp_path / "keep.csv").read_text() == "kept\n"


@pytest.mark.parametrize(
    ("argv", "option", "typed"),
    [
        (
            ["plan", "--dz-polygon", "zone.geojson/", "--target-at", "45", "7", "--heading", "30"],
            "--dz-polygon",
            "zone.geojson/",
        ),
        (["simulate", "--atmosphere-table", "atm.csv/"], "--atmosphere-table", "atm.csv/"),
        (["weather", "w.nc/"], "weather", "w.nc/"),
        (["track", "J3.CSV/"], "log", "J3.CSV/"),
        # measured before: read as prog.csv, exit 0
        (
            ["simulate", "--canopy", "sport", "--heading-programme", "prog.csv/", "--json", "out.json"],
            "--heading-programme",
            "prog.csv/",
        ),
    ],
    ids=["dz-polygon", "atmosphere-table", "weather-file", "track-log", "heading-programme"],
)
def test_an_input_read_before_the_outputs_checks_typed_as_a_folder_is_refused(
    argv, option, typed, capsys, tmp_path, monkeypatch
):
    # measured before: read as the file, and refused for its contents under the name without its slash
    monkeypatch.chdir(tmp_path)
    for name in ("zone.geojson", "atm.csv", "w.nc", "J3.CSV"):
        (tmp_path / name).write_text("x\n")
    (tmp_path / "prog.csv").write_text("t,heading\n0,0\n10,90\n")
    assert refused(argv, capsys) == f"paratrooper: error: {option}: '{typed}' names a folder, expected a file"
    assert not (tmp_path / "out.json").exists()


@pytest.mark.parametrize(
    ("text", "key"),
    [('wind_table = "w.csv/"\nheading = 30.0\n', "wind_table"), ('atmosphere_table = "a.csv/"\n', "atmosphere_table")],
)
def test_a_scenarios_file_key_typed_as_a_folder_is_refused(text, key, capsys, tmp_path):
    # measured before: 'sounding.csv/' in a scenario was read as sounding.csv
    (tmp_path / "w.csv").write_text("altitude,speed,direction\n0,5,270\n6000,5,270\n")
    (tmp_path / "a.csv").write_text("x\n")
    scenario = tmp_path / "day.toml"
    scenario.write_text('drag_law = "vector"\n' + text)
    line = refused(["simulate", "--scenario", str(scenario), "--fidelity", "fast"], capsys)
    assert line.startswith(f"paratrooper: error: {key} in {scenario}: '")
    assert line.endswith("/' names a folder, expected a file")


def test_library_readers_refuse_a_file_typed_as_a_folder(tmp_path):
    from paratrooper.errors import ParameterError
    from paratrooper.logs.tracks import read_track
    from paratrooper.physics.wind import read_wind_table

    for read in (read_track, read_wind_table):
        with pytest.raises(ParameterError, match=r"names a folder, expected a file$"):
            read(f"{tmp_path}/x.csv/")


LAW = (
    "wind needs the 'vector' law (drag along the velocity relative to the air); the report's 'component' law depends "
    "on the axes, so it has no relative-wind form: give --drag-law vector"
)


@pytest.mark.parametrize(
    "argv",
    [
        ["dispersion", "--vary", "wind-x=normal:0:1", "--samples", "2"],
        ["dispersion", "--vary", "wind-x=normal:3:1", "--samples", "2"],
        [
            "plan",
            "--vary",
            "wind-x=normal:0:1",
            "--samples",
            "2",
            "--target",
            "45",
            "7",
            "--heading",
            "30",
            "--dz-radius",
            "100",
        ],
    ],
    ids=["calm-centre", "windy-centre", "plan"],
)
def test_a_wind_only_drawn_under_the_default_law_is_named_by_its_distribution(capsys, no_solve, argv):
    # measured before: "--drag-law: every sample is invalid, e.g. sample 0: drag_law: wind needs ...", an option
    # nobody typed, and no word of how to give the law
    assert refused(argv, capsys) == f"paratrooper: error: --vary wind-x=normal:{argv[2][-3]}:1: {LAW}"


def test_a_scenarios_drawn_wind_under_the_default_law_is_named_by_the_scenario(tmp_path, capsys, no_solve):
    scenario = tmp_path / "c2.toml"
    scenario.write_text('[uncertainty]\nwind_x = "normal:0:1"\n', encoding="utf-8")
    line = refused(["dispersion", "--scenario", str(scenario), "--samples", "2"], capsys)
    assert (
        line == f'paratrooper: error: uncertainty.wind_x in {scenario}: {LAW}, or drag_law = "vector" in the scenario'
    )


@pytest.mark.parametrize(
    ("extra", "lacking"),
    [
        ([], "a drop zone (--dz-radius or --dz-polygon) and --vary"),
        (["SCENARIO"], "a drop zone (--dz-radius or --dz-polygon)"),
    ],
)
def test_a_plans_samples_name_what_its_monte_carlo_lacks(tmp_path, capsys, no_solve, extra, lacking):
    # measured before: "give a drop zone and --vary" beside a scenario whose [uncertainty] is the vary
    scenario = tmp_path / "u.toml"
    scenario.write_text('[uncertainty]\nwind_x = {distribution = "normal", mean = 0, std = 2}\n', encoding="utf-8")
    given = ["--scenario", str(scenario)] if extra else []
    line = refused(["plan", *given, "--samples", "3", "--target-at", "45", "7", "--heading", "0"], capsys)
    assert line == (
        f"paratrooper: error: --samples: is for the Monte Carlo of a drop zone's probabilities: give {lacking}, or "
        "leave it out"
    )


@pytest.mark.parametrize("backend", ["webagg", "module://matplotlib.backends.backend_webagg"])
def test_show_takes_webagg_by_its_name_and_by_its_module(monkeypatch, backend):
    # measured before: the module form was "--show: matplotlib has no window ... no display", where webagg, the same
    # backend, drew in a browser; the backend's loading (a server) is stood in for, its module's canvas is real
    pytest.importorskip("tornado")
    import matplotlib
    import matplotlib.backends.backend_webagg as webagg
    import matplotlib.pyplot as plt

    from paratrooper.cli.main import _check_display

    monkeypatch.setattr(matplotlib, "get_backend", lambda: backend)
    monkeypatch.setattr(plt, "switch_backend", lambda name: None)
    monkeypatch.setattr(plt, "_get_backend_mod", lambda: webagg)
    _check_display()  # no refusal
