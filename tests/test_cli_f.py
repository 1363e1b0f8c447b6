"""Command-line checks: the glide ratio's range, a streamed CSV refused before the work, a glide canopy's preset
named in its table, comments in a heading programme, and the ``--map`` suffixes."""

from __future__ import annotations

import errno
import os
from pathlib import Path

import numpy as np
import pytest

from paratrooper.cli.main import build_parser, main
from paratrooper.cli.options import check_output_paths, jump_from_args
from paratrooper.errors import OutputError, ParameterError
from paratrooper.io.files import StreamedCSV, check_outputs, write_error
from paratrooper.physics.glide import MAX_GLIDE_RATIO, PRESETS, GlideCanopy
from paratrooper.planning.dispersion import run_dispersion
from paratrooper.planning.uncertainty import Normal
from paratrooper.scenario.jump import Jump

FULL = pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full")
DISPERSION = ["dispersion", "--vary", "mass=normal:80:5", "--samples", "2", "--seed", "1", "--fidelity", "fast"]


def refused(argv: list[str], capsys, status: int = 2) -> str:
    """Run `argv`, check its status and that it printed one line on stderr; return the line."""
    assert main(argv) == status
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    return lines[0]


@pytest.fixture
def solves(monkeypatch) -> list[object]:
    """The jumps handed to the solver: none, for an input refused before the work."""
    import paratrooper.gekko.simulation as simulation

    calls: list[object] = []

    def solve(jump, *args, **kwargs):
        calls.append(jump)
        raise AssertionError("a solve ran before the input was checked")

    monkeypatch.setattr(simulation, "simulate", solve)
    return calls


class _FullDisk:
    """The os module as the package's file writing sees it on a full disk: every write refused."""

    def __getattr__(self, name: str) -> object:
        return getattr(os, name)

    @staticmethod
    def write(fd: int, data: object) -> int:
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))


@pytest.fixture
def full_disk(monkeypatch) -> None:
    """Refuse every write of :mod:`paratrooper.io.files` with ENOSPC, as a full disk does a regular file's."""
    import paratrooper.io.files as files

    monkeypatch.setattr(files, "os", _FullDisk())


# --- the glide ratio: a physical range, refused at once beyond it ---------------------------------------------


@pytest.mark.parametrize(("ratio", "shown"), [("12.5", "12.5"), ("30", "30.0"), ("100", "100.0")])
def test_a_glide_ratio_no_fabric_wing_flies_is_refused_before_the_solve(ratio, shown, capsys, solves):
    line = refused(["simulate", "--canopy", "mc6", "--deploy-altitude", "1000", "--glide-ratio", ratio], capsys)
    assert line == f"paratrooper: error: --glide-ratio: must be a finite number >= 0.01 and <= 12 [-], got {shown}"


def test_a_full_brake_glide_ratio_has_the_same_range(capsys, solves):
    argv = ["simulate", "--canopy", "mc6", "--brakes", "0.5", "--brake-airspeed", "3", "--brake-glide-ratio", "13"]
    line = refused(argv, capsys)
    assert line == "paratrooper: error: --brake-glide-ratio: must be a finite number >= 0.01 and <= 12 [-], got 13.0"


@pytest.mark.parametrize(
    ("glide", "why"),
    [(11.0, "the best competition paraglider's, about 11 (paraglidingabc.com, Wikipedia)"), (3.0, "a ram-air's")],
)
def test_a_published_canopy_glide_is_taken(glide, why):
    assert GlideCanopy(airspeed=10.0, glide_ratio=glide, max_turn_rate=30.0).glide_ratio == glide, why


def test_the_limit_is_below_a_hang_gliders_glide():
    # a hang glider glides about 15 (Wikipedia, Paragliding): a rigid wing, which no canopy is
    assert MAX_GLIDE_RATIO < 15.0


@pytest.mark.slow
def test_the_largest_glide_ratio_lands_and_glides_at_it(gekko_tmp):
    """The MC-6 jump at the limit lands; in still air its settled glide is the trim's, x over y equal to E."""
    from paratrooper import simulate

    argv = ["simulate", "--canopy", "mc6", "--deploy-altitude", "1000", "--duration", "ground"]
    jump = jump_from_args(build_parser().parse_args([*argv, "--glide-ratio", f"{MAX_GLIDE_RATIO:g}"]))
    result = simulate(jump)
    assert result.landing is not None
    # 60 s after the fill the glide's oscillation is gone: measured 7e-5 off from 10 s on, 5e-8 from 30 s, 1e-9
    # from 60 s
    start = result.deploy.t + jump.canopy.fill_time + 60.0
    k = int(np.searchsorted(result.t, start))
    glide = (result.x[-1] - result.x[k]) / (result.y[k] - result.y[-1])
    assert glide == pytest.approx(MAX_GLIDE_RATIO, rel=1e-6)


# --- a streamed CSV refused before the work: status 2; after it: status 1 ---------------------------------------


@FULL
def test_a_dispersions_csv_refused_before_any_sample_is_status_2(capsys, tmp_path, solves):
    scenario = Path(__file__).resolve().parent.parent / "examples" / "isa.toml"
    argv = ["dispersion", "--scenario", str(scenario), "--samples", "60", "--seed", "1", "--fidelity", "accurate"]
    line = refused([*argv, "--csv", "/dev/full", "--json", str(tmp_path / "j1.json")], capsys)
    assert line == "paratrooper: error: --csv: cannot write '/dev/full': No space left on device"


@FULL
def test_no_sample_runs_when_the_csv_header_is_refused(capsys, tmp_path, solves):
    assert main([*DISPERSION, "--quiet", "--csv", "/dev/full", "--json", str(tmp_path / "j.json")]) == 2
    assert solves == []


@FULL
def test_no_json_is_written_when_the_csv_header_is_refused(capsys, tmp_path, solves):
    data = tmp_path / "j.json"
    main([*DISPERSION, "--quiet", "--csv", "/dev/full", "--json", str(data)])
    assert not data.exists()


@FULL
def test_a_library_caller_gets_an_input_error_for_a_csv_refused_before_the_samples(solves):
    with pytest.raises(ParameterError) as info:
        run_dispersion(Jump(), {"mass": Normal(80.0, 5.0)}, 2, 1, csv_path="/dev/full")
    assert not isinstance(info.value, OutputError)


def test_a_csv_file_refused_at_its_header_is_not_left_behind(tmp_path, capsys, full_disk):
    path = tmp_path / "rows.csv"
    assert main([*DISPERSION, "--quiet", "--csv", str(path)]) == 2
    assert not path.exists()


def test_a_csv_refused_after_the_samples_ran_is_status_1(capsys, monkeypatch, tmp_path, gekko_tmp):
    real = StreamedCSV.write

    def full_after_the_header(self, text):  # the disk fills once the header is written
        if self.whole:
            raise write_error(self.target, OSError(errno.ENOSPC, os.strerror(errno.ENOSPC)))
        real(self, text)

    monkeypatch.setattr(StreamedCSV, "write", full_after_the_header)
    path = tmp_path / "rows.csv"
    line = refused([*DISPERSION, "--workers", "1", "--quiet", "--csv", str(path)], capsys, status=1)
    assert line.startswith("paratrooper: error: --csv: cannot write ")
    assert line.endswith("rows.csv': No space left on device")


def test_a_header_refused_by_the_system_is_no_output_error(tmp_path, full_disk):
    stream = StreamedCSV(check_outputs({"--csv": tmp_path / "h.csv"})["--csv"])
    with pytest.raises(ParameterError) as info:
        stream.write_header("a,b\n")
    stream.discard_if_empty()
    assert not isinstance(info.value, OutputError)


# --- a glide canopy's preset, named in its table -----------------------------------------------------------


@pytest.mark.parametrize(("value", "shown"), [('"bogus"', "'bogus'"), ('"t10"', "'t10'"), ("3", "3")])
def test_a_glide_canopy_tables_unknown_preset_names_the_preset_key(value, shown, tmp_path, capsys):
    path = tmp_path / "pb.toml"
    path.write_text(f"[glide_canopy]\npreset = {value}\n")
    line = refused(["simulate", "--scenario", str(path)], capsys)
    expected = f"glide_canopy.preset in {path}: must be one of {', '.join(PRESETS)}, got {shown}"
    assert line == f"paratrooper: error: {expected}"


def test_a_glide_canopy_given_as_a_name_may_still_be_a_table(tmp_path, capsys):
    path = tmp_path / "pn.toml"
    path.write_text('glide_canopy = "bogus"\n')
    line = refused(["simulate", "--scenario", str(path)], capsys)
    assert line.endswith(f"must be one of {', '.join(PRESETS)} or a table, got 'bogus'")


def test_a_known_preset_in_a_table_is_changed_by_the_tables_keys():
    canopy = GlideCanopy.from_value({"preset": "ram-air", "max_turn_rate": 30.0})
    assert canopy == PRESETS["ram-air"].with_(max_turn_rate=30.0)


# --- a heading programme's comments, read as a wind table's ----------------------------------------------------


@pytest.mark.parametrize(
    "text",
    [
        "# my turns\nt,heading\n0,0\n10,90\n",
        "t,heading\n# the turn\n0,0\n\n10,90\n",
        "  # indented\nt,heading\n0,0\n10,90\n",
    ],
    ids=["before the header", "between rows", "indented"],
)
def test_a_heading_programmes_comment_lines_are_left_out(text, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "hc.csv").write_text(text)
    argv = ["simulate", "--canopy", "mc6", "--deploy-altitude", "1000", "--heading-programme", "hc.csv"]
    jump = jump_from_args(build_parser().parse_args(argv))
    assert jump.canopy.heading_programme == ((0.0, 0.0), (10.0, 90.0))


def test_a_wind_table_takes_the_same_comment_line(tmp_path, monkeypatch):
    from paratrooper.physics.wind import read_wind_table

    (tmp_path / "wc.csv").write_text("# my turns\naltitude,wind_x,wind_z\n0,1,2\n1000,3,4\n")
    assert read_wind_table(tmp_path / "wc.csv").altitude == (0.0, 1000.0)


# --- --map: the suffixes the check takes are those its message names --------------------------------------------


@pytest.mark.parametrize("name", ["x.html", "x.htm", "X.HTM"])
def test_a_map_ending_in_html_or_htm_is_taken(name, tmp_path):
    assert list(check_output_paths({"--map": tmp_path / name})) == ["--map"]


@pytest.mark.parametrize(
    "argv",
    [
        ["simulate", "--exit", "45", "7", "--heading", "30"],
        ["dispersion", "--vary", "mass=uniform:80:90", "--samples", "2", "--exit", "45", "7", "--heading", "30"],
        ["plan", "--target-at", "45", "7", "--heading", "30"],
        ["guide", "--open-at", "45", "7", "--target", "100", "0"],
        ["track", str(Path(__file__).parent / "data" / "skyderby-warmup-excerpt.CSV")],
    ],
    ids=lambda argv: argv[0],
)
def test_a_kml_under_another_suffix_is_refused_before_any_work(argv, tmp_path, capsys, monkeypatch):
    # measured before: plan wrote plain KML as x.kmz (a zip, to Google Earth) after 28 s of solving
    monkeypatch.chdir(tmp_path)
    line = refused([*argv, "--kml", "x.kmz"], capsys)
    assert line == "paratrooper: error: --kml: must end in .kml, got 'x.kmz'"
    assert list(tmp_path.iterdir()) == []


def test_a_map_of_another_suffix_is_refused_naming_both_suffixes(capsys):
    line = refused(["plan", "--target-at", "45", "7", "--heading", "30", "--map", "x.txt"], capsys)
    assert line == "paratrooper: error: --map: must end in .html or .htm, got 'x.txt'"


@pytest.mark.parametrize(
    ("varied", "typed", "option"),
    [
        ("freefall-drag-area=normal:0.5:0.05", ["--drag-freefall", "0.2"], "--drag-freefall"),  # the default's value
        ("freefall-drag-area=normal:0.5:0.05", ["--drag-freefall", "0.9"], "--drag-freefall"),
        ("canopy-diameter=normal:7:0.2", ["--canopy-cd", "0.56", "--drag-open", "10"], "--drag-open"),
    ],
)
def test_a_varied_parameter_that_replaces_a_typed_option_is_refused_naming_it(capsys, solves, varied, typed, option):
    # measured before: --drag-freefall 0.2 (the report's value) dropped without a word, and the diameter beside a
    # typed --drag-open refused as "canopy_diameter and canopy_cd go together: give both", both given
    name = varied.split("=")[0].replace("-", "_")
    line = refused(["dispersion", "--vary", varied, *typed, "--samples", "2", "--fidelity", "fast"], capsys)
    assert line == (
        f"paratrooper: error: --vary {varied}: varies {name}, which replaces the typed {option}: give one of them"
    )
    assert solves == []


def test_two_options_that_exclude_each_other_say_what_is_allowed(capsys):
    # measured before: "--canopy-diameter: not allowed with argument --descent-rate", argparse's, which said neither
    from tests.test_option_names import parse_refused

    line = parse_refused(["size", "--descent-rate", "8", "--canopy-diameter", "7"], capsys)
    assert line == "paratrooper: error: --canopy-diameter: give either --descent-rate or --canopy-diameter, not both"
