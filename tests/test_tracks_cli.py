"""``paratrooper track`` and ``paratrooper fit`` on the command line: outputs, exit statuses, one-line errors."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from paratrooper.cli.main import main
from tests.test_tracks_phases import climb_to, const, profile, standard_jump

DATA = Path(__file__).parent / "data"
WINGSUIT = DATA / "skyderby-fs2-excerpt.CSV"
BASE = DATA / "skyderby-loen-jump.CSV"
WARMUP = DATA / "skyderby-warmup-excerpt.CSV"


def run(capsys, *argv):
    status = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return status, out, err


def one_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    return lines[0]


def test_track_writes_phases_and_figures(tmp_path, capsys):
    status, out, err = run(capsys, "track", WINGSUIT, "--json", tmp_path / "p.json", "--figures", tmp_path / "fig")
    assert status == 0, err
    assert "exit      t =     17." in out
    data = json.loads((tmp_path / "p.json").read_text())
    assert set(data["exit"]) >= {"t", "time", "altitude", "height"}
    assert set(data["opening"]) >= {"t_start", "t_end", "peak_drag_g"}
    assert data["exit"]["time"].startswith("2023-07-29T13:51:4")
    assert data["landing"]["t"] == pytest.approx(306.3, abs=0.5)
    assert data["ground_elevation"] == pytest.approx(271.8, abs=3.0)
    assert data["log"]["format"] == "flysight2"
    assert sorted(p.name for p in (tmp_path / "fig").iterdir()) == [
        "ground_track.png",
        "track_altitude.png",
        "track_speed.png",
    ]


def test_track_of_a_log_without_a_jump(tmp_path, capsys):
    # an answer of "no", written as a log beside others has it (it was not written, alone)
    status, out, err = run(capsys, "track", WARMUP, "--json", tmp_path / "p.json", "--geojson", tmp_path / "p.geojson")
    assert status == 1
    reason = one_line(err)
    assert reason.startswith("paratrooper: no jump in")
    data = json.loads((tmp_path / "p.json").read_text(encoding="utf-8"))
    assert set(data) == {"log", "no_jump"}
    assert reason.endswith(data["no_jump"])
    kinds = [f["properties"]["kind"] for f in json.loads((tmp_path / "p.geojson").read_text())["features"]]
    assert kinds == ["ground_track"]


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", "paratrooper: error: log: "),
        ("hello,world\n1,2\n", "paratrooper: error: log: "),
        ("time,hMSL\n0,100\n1,x\n", "line 3: hMSL 'x' is not a finite number"),
    ],
)
def test_track_of_a_bad_file(tmp_path, capsys, text, message):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    status, out, err = run(capsys, "track", path, "--json", tmp_path / "p.json")
    assert status == 2
    assert message in one_line(err)
    assert not (tmp_path / "p.json").exists()


def test_track_into_a_missing_folder(tmp_path, capsys):
    status, out, err = run(capsys, "track", WINGSUIT, "--json", tmp_path / "none" / "p.json")
    assert status == 2
    assert "--json" in one_line(err)


def test_fit_of_a_log_without_a_jump(tmp_path, capsys):
    status, out, err = run(capsys, "fit", WARMUP, "--json", tmp_path / "f.json")
    assert status == 1
    assert "no jump" in one_line(err)
    assert not (tmp_path / "f.json").exists()


def test_fit_of_a_hop_and_pop_fits_nothing(tmp_path, capsys):
    pieces = standard_jump(
        [*climb_to(1500.0), (20.0, const(0.0), const(40.0))], freefall_time=4.0, exit_altitude=1500.0
    )
    path = tmp_path / "hop.csv"
    path.write_text(profile(pieces)[0])
    status, out, err = run(capsys, "fit", path, "--json", tmp_path / "f.json", "--scenario-out", tmp_path / "s.toml")
    assert status == 1
    assert one_line(err).startswith("paratrooper: nothing fitted: the free fall is too short to fit")
    assert not (tmp_path / "f.json").exists()
    assert not (tmp_path / "s.toml").exists()


@pytest.mark.parametrize(
    ("option", "parameter"),
    [
        ("--holdout=-3", "--holdout"),
        ("--mass=0", "--mass"),
        ("--band-height=0", "--band-height"),
        ("--workers=0", "--workers"),
    ],
)
def test_fit_with_a_bad_option(tmp_path, capsys, option, parameter):
    status, out, err = run(capsys, "fit", BASE, option, "--json", tmp_path / "f.json")
    assert status == 2
    assert one_line(err).startswith(f"paratrooper: error: {parameter}: must be")
    assert not (tmp_path / "f.json").exists()


@pytest.mark.slow
def test_fit_writes_json_scenario_and_figures(tmp_path, capsys):
    status, out, err = run(
        capsys,
        "fit",
        BASE,
        "--mass",
        "90",
        "--holdout",
        "5",
        "--json",
        tmp_path / "f.json",
        "--scenario-out",
        tmp_path / "base.toml",
        "--figures",
        tmp_path / "fig",
    )
    assert status == 0, err
    data = json.loads((tmp_path / "f.json").read_text(), parse_constant=lambda c: pytest.fail(f"JSON holds {c}"))
    assert data["points"] > 100
    assert data["segment"]["t_start"] == pytest.approx(59.6, abs=0.5)
    assert data["drag_area"]["value"] == pytest.approx(90.0 * data["drag_area_per_mass"]["value"])
    assert data["holdout"]["points"] >= 20
    assert sorted(p.name for p in (tmp_path / "fig").iterdir()) == [
        "fit_altitude.png",
        "fit_drag.png",
        "fit_residuals.png",
        "fit_speed.png",
    ]
    from paratrooper.scenario.file import load_jump

    jump = load_jump(tmp_path / "base.toml")
    assert jump.jumper.mass == 90.0
    assert jump.flat["deploy_altitude"] == pytest.approx(279.0, abs=5.0)
    assert jump.ground_elevation == pytest.approx(6.9, abs=1.0)


@pytest.mark.slow
def test_simulate_runs_the_fitted_scenario(tmp_path, capsys, subprocess_env):
    status, out, err = run(capsys, "fit", BASE, "--no-varying", "--scenario-out", tmp_path / "base.toml")
    assert status == 0, err
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "paratrooper",
            "simulate",
            "--scenario",
            str(tmp_path / "base.toml"),
            "--fidelity",
            "fast",
        ],
        capture_output=True,
        text=True,
        env=subprocess_env,
        timeout=600,
    )
    assert done.returncode == 0, done.stderr
    assert "landing" in done.stdout


@pytest.mark.slow
def test_fit_that_does_not_converge(tmp_path, capsys):
    status, out, err = run(
        capsys, "fit", BASE, "--max-iter", "2", "--json", tmp_path / "f.json", "--figures", tmp_path / "fig"
    )
    assert status == 1
    assert one_line(err).startswith(
        "paratrooper: solve failed: fit of constant drag and wind: no solution within the iteration limit of 2"
    )
    assert not (tmp_path / "f.json").exists()
    assert not (tmp_path / "fig").exists()


# -- several logs, kinds, gaps and bad rows on the command line -----------------------------------------


def with_rows_cut(source: Path, target: Path, t0: float, t1: float) -> Path:
    """`source` (FlySight 2) without its $GNSS lines from t0 to t1 seconds after its first line: a recording gap."""
    import numpy as np

    lines = source.read_text(encoding="utf-8").splitlines()
    stamps = [line.split(",")[1] for line in lines if line.startswith("$GNSS,")]
    start = np.datetime64(stamps[0].rstrip("Z"))
    kept = []
    for line in lines:
        if line.startswith("$GNSS,"):
            t = (np.datetime64(line.split(",")[1].rstrip("Z")) - start) / np.timedelta64(1, "s")
            if t0 < t < t1:
                continue
        kept.append(line)
    target.write_text("\n".join(kept) + "\n", encoding="utf-8")
    return target


def test_an_8_s_gap_at_the_exit_is_reported_in_the_gap_not_at_a_hook_turn(tmp_path, capsys):
    """The wingsuit excerpt's exit is at t = 17.6 s (3457 m): 8 s cut from 16.6 s on leave the exit in the gap."""
    path = with_rows_cut(WINGSUIT, tmp_path / "TRACK.CSV", 16.6, 24.6)
    status, out, err = run(capsys, "track", path, "--json", tmp_path / "p.json")
    assert status == 0, err
    data = json.loads((tmp_path / "p.json").read_text())
    exit_ = data["exit"]
    assert exit_["status"] == "in_gap"
    assert exit_["earliest"] == pytest.approx(16.6, abs=0.2)
    assert exit_["latest"] == pytest.approx(24.6, abs=0.2)
    assert exit_["earliest"] <= exit_["t"] <= exit_["latest"]
    # the aircraft's altitude, not that of the fall after the gap, and the deploy as without the gap
    assert exit_["altitude"] == pytest.approx(3456.9, abs=5.0)
    assert data["deploy"]["t"] == pytest.approx(141.0, abs=0.5)
    assert "in a recording gap" in out


def test_flysight2_rows_with_negative_milliseconds_do_not_refuse_the_log(tmp_path, capsys):
    lines = WINGSUIT.read_text(encoding="utf-8").splitlines()
    rows = [i for i, line in enumerate(lines) if line.startswith("$GNSS,")]
    for i in (rows[200], rows[900]):
        cells = lines[i].split(",")
        cells[1] = cells[1][:20] + "-001Z"
        lines[i] = ",".join(cells)
    path = tmp_path / "TRACK.CSV"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    status, out, err = run(capsys, "track", path, "--json", tmp_path / "p.json")
    assert status == 0, err
    notes = json.loads((tmp_path / "p.json").read_text())["log"]["notes"]
    assert [n["rows"] for n in notes if n["kind"] == "malformed"] == [2]
    assert "2 rows dropped with a time that cannot be read" in out


def test_track_json_has_the_kind_and_its_evidence(tmp_path, capsys):
    status, out, err = run(capsys, "track", WINGSUIT, "--json", tmp_path / "p.json")
    assert status == 0, err
    data = json.loads((tmp_path / "p.json").read_text())
    assert data["kind"] == "wingsuit"
    evidence = data["kind_evidence"]
    assert evidence["exit_from"] == "aircraft"
    assert evidence["glide_ratio"] > 1.5
    assert set(evidence) >= {"vertical_speed", "horizontal_speed", "vertical_speed_sea_level", "fractions"}
    assert [j["kind"] for j in data["jumps"]] == ["wingsuit"]
    assert "kind      wingsuit:" in out


def test_track_of_several_logs_one_summary_and_one_map(tmp_path, capsys):
    outputs = ["--json", tmp_path / "all.json", "--geojson", tmp_path / "all.geojson", "--kml", tmp_path / "all.kml"]
    outputs += ["--map", tmp_path / "all.html"]
    status, out, err = run(capsys, "track", WINGSUIT, BASE, WARMUP, *outputs)
    assert status == 0, err
    assert "no jump in" in err
    data = json.loads((tmp_path / "all.json").read_text())
    assert [row["kind"] if row["jump"] else None for row in data["summary"]] == ["wingsuit", "base", None]
    assert len(data["logs"]) == 3
    assert data["logs"][2]["no_jump"].startswith("no jump found")
    features = json.loads((tmp_path / "all.geojson").read_text())["features"]
    kinds = [f["properties"]["kind"] for f in features]
    # a ground track for each log with positions, and each jump's exit, deploy and landing
    assert kinds.count("ground_track") == 3
    assert kinds.count("exit") == 2
    assert kinds.count("landing") == 2
    assert (tmp_path / "all.kml").read_text().startswith("<?xml")
    page = (tmp_path / "all.html").read_text()
    assert "skyderby-loen-jump.CSV" in page
    # offline: Leaflet inlined, no script loaded from elsewhere
    assert "<script src=" not in page
    lines = out.splitlines()
    table = lines.index(next(line for line in lines if line.startswith("log ") and "jump" in line))
    assert "skyderby-warmup-excerpt.CSV" in lines[table + 3]


def test_track_of_several_logs_none_with_a_jump(tmp_path, capsys):
    # a second log, not the same one twice nor a copy (which are refused): the warm-up 2 m north, a day later
    lines = Path(WARMUP).read_text(encoding="utf-8").splitlines()
    rows = [line.split(",") for line in lines[2:]]
    for cells in rows:
        cells[0] = cells[0].replace("2017-11-11", "2017-11-12")
        cells[1] = f"{float(cells[1]) + 2.0 / 111_320.0:.7f}"
    other = tmp_path / "warmup-moved.CSV"
    other.write_text("\n".join(lines[:2] + [",".join(c) for c in rows]) + "\n", encoding="utf-8")
    status, out, err = run(capsys, "track", WARMUP, other, "--json", tmp_path / "p.json")
    assert status == 1
    data = json.loads((tmp_path / "p.json").read_text(encoding="utf-8"))
    assert [row["jump"] for row in data["summary"]] == [None, None]
    assert [set(log) for log in data["logs"]] == [{"log", "no_jump"}, {"log", "no_jump"}]


def test_logs_of_one_name_are_told_apart_on_the_maps(tmp_path, capsys):
    # FlySight 2 names every log TRACK.CSV: the summary said its folder, the maps "TRACK.CSV" three times
    for folder, source in (("24-08-03", WINGSUIT), ("24-08-04", BASE)):
        (tmp_path / folder).mkdir()
        (tmp_path / folder / "TRACK.CSV").write_bytes(source.read_bytes())
    logs = [tmp_path / "24-08-03" / "TRACK.CSV", tmp_path / "24-08-04" / "TRACK.CSV"]
    status, out, err = run(capsys, "track", *logs, "--geojson", tmp_path / "m.geojson", "--kml", tmp_path / "m.kml")
    assert status == 0, err
    features = json.loads((tmp_path / "m.geojson").read_text(encoding="utf-8"))["features"]
    tracks = [f["properties"]["name"] for f in features if f["properties"]["kind"] == "ground_track"]
    assert tracks == ["24-08-03/TRACK.CSV", "24-08-04/TRACK.CSV"]
    exits = [f["properties"]["name"] for f in features if f["properties"]["kind"] == "exit"]
    assert exits == ["exit: 24-08-03/TRACK.CSV", "exit: 24-08-04/TRACK.CSV"]
    assert "paratrooper track: 24-08-03/TRACK.CSV, 24-08-04/TRACK.CSV" in (tmp_path / "m.kml").read_text()


@pytest.mark.parametrize(
    ("extra", "parameter"),
    [
        (["--figures", "FIG"], "--figures"),
        (["--map", "map.txt"], "--map"),
    ],
)
def test_track_of_several_logs_bad_outputs(tmp_path, capsys, extra, parameter):
    extra = [str(tmp_path / e) if e in ("FIG", "map.txt") else e for e in extra]
    status, out, err = run(capsys, "track", WINGSUIT, BASE, *extra, "--json", tmp_path / "p.json")
    assert status == 2
    assert one_line(err).startswith(f"paratrooper: error: {parameter}: ")
    assert not (tmp_path / "p.json").exists()
    assert not (tmp_path / "FIG").exists()


def test_track_map_of_logs_without_positions(tmp_path, capsys):
    path = tmp_path / "alt.csv"
    path.write_text("time,altitude\n" + "".join(f"{i},{1000 - i}\n" for i in range(20)))
    status, out, err = run(capsys, "track", path, "--geojson", tmp_path / "m.geojson")
    assert status in (1, 2)
    assert not (tmp_path / "m.geojson").exists()


@pytest.mark.parametrize("option", ["--geojson", "--kml", "--map"])
def test_a_map_of_a_jump_logged_without_positions_is_refused_before_any_output(tmp_path, capsys, option):
    # measured before: the 10-line analysis on the standard output, then "--kml: the logs have no positions
    # (lat, lon): there is nothing to put on a map" and exit status 2
    from tests.test_tracks_phases import altitude_only, profile

    text, _ = profile(standard_jump(climb_to(1500.0), freefall_time=20.0, exit_altitude=1500.0, after=5.0))
    log = tmp_path / "alt.csv"
    log.write_text(altitude_only(text), encoding="utf-8")
    target = tmp_path / {"--map": "m.html", "--kml": "m.kml"}.get(option, "m.geojson")
    status, out, err = run(capsys, "track", log, "--json", tmp_path / "p.json", option, target)
    assert one_line(err) == (
        f"paratrooper: error: {option}: the logs have no positions (lat, lon): there is nothing to put on a map"
    )
    assert status == 2
    assert out == ""
    assert not (tmp_path / "p.json").exists()
    assert not target.exists()


def test_figures_shade_the_gap_an_exit_lies_in(tmp_path):
    from matplotlib.patches import Patch

    from paratrooper.logs.phases import find_phases
    from paratrooper.logs.tracks import read_track
    from paratrooper.plotting.tracks import plot_track_altitude

    track = read_track(with_rows_cut(WINGSUIT, tmp_path / "TRACK.CSV", 16.6, 24.6))
    phases = find_phases(track)
    drawn = plot_track_altitude(track, phases)
    assert len(drawn["phases"]) == 5  # exit, deploy, canopy flight, landing, and the exit's gap
    span = drawn["phases"][-1]
    assert isinstance(span, Patch)
    box = span.get_path().transformed(span.get_patch_transform()).get_extents()
    assert box.x0 == pytest.approx(phases.exit.earliest)
    assert box.x1 == pytest.approx(phases.exit.latest)


def test_json_on_the_standard_output_is_not_announced_as_a_file(capsys):
    """``--json -``: the JSON on stdout, and no ``wrote`` line (announce names files only)."""
    assert main(["track", str(DATA / "skyderby-loen-jump.CSV"), "--json", "-"]) == 0
    out, err = capsys.readouterr()
    assert json.loads(out)
    assert "wrote" not in err


def test_every_wrote_line_goes_through_announce():
    """The command line's ``wrote PATH`` lines come from the one function that writes them."""
    root = Path(__file__).parent.parent / "paratrooper"
    found = [
        str(path.relative_to(root))
        for path in sorted(root.rglob("*.py"))
        for line in path.read_text(encoding="utf-8").splitlines()
        if "wrote {" in line
    ]
    assert found == ["cli/options.py"]  # announce's own print


@pytest.mark.parametrize("argv", [["size", "--json", "out.json"], ["track", str(BASE), "--json", "out.json"]])
def test_a_checked_output_is_announced_by_the_name_given(tmp_path, monkeypatch, capsys, argv):
    # as every other subcommand's outputs are (docs: "wrote plan.json"), not by the resolved absolute path
    monkeypatch.chdir(tmp_path)
    status, out, err = run(capsys, *argv)
    assert status == 0, err
    assert out.splitlines()[-1] == "wrote out.json"


def test_fit_says_which_jump_of_a_log_of_two_it_fits(tmp_path):
    """A log of two jumps: the fit of the first is announced as such, the second's exit named (not lost silently)."""
    import io
    import re

    from paratrooper.cli.log_options import first_jump
    from paratrooper.logs.tracks import read_track
    from tests.synthetic_tracks import BODIES, aircraft, fly, kind_log, land, open_canopy, skydive

    legs = [*skydive("belly")[:-1], land(120.0), aircraft(3900.0 / 8.0, rate=8.0, was=0.0, was_speed=0.0)]
    legs += [aircraft(30.0, was=8.0), fly(40.0, BODIES["freefly"]), open_canopy(), land()]
    log = kind_log(legs)
    path = tmp_path / "two.csv"
    path.write_text(log.text, encoding="utf-8")
    stream = io.StringIO()
    phases = first_jump(read_track(path), stream)
    assert phases.exit.t == pytest.approx(log.exits[0], abs=0.5)
    note = stream.getvalue().strip()
    assert note.startswith("note: the log holds 2 jumps")
    exits = [float(x) for x in re.findall(r"([\d.]+) s", note.split("exits at t = ")[1])]
    assert exits == pytest.approx(list(log.exits), abs=0.5)
    assert note.endswith("the first is fitted")


@pytest.mark.slow
def test_fit_json_counts_the_rows_it_dropped(tmp_path, capsys):
    """``fit --json`` carries the log's notes as ``track --json`` does: a NaN cell is one row dropped, counted."""
    lines = BASE.read_text(encoding="utf-8").splitlines()
    cells = lines[40].split(",")
    cells[6] = "NaN"  # velD of a fix on the ground before the jump
    lines[40] = ",".join(cells)
    path = tmp_path / "nan.CSV"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    status, out, err = run(capsys, "fit", path, "--no-varying", "--no-bands", "--json", tmp_path / "f.json")
    assert status == 0, err
    data = json.loads((tmp_path / "f.json").read_text(), parse_constant=lambda c: pytest.fail(f"JSON holds {c}"))
    dropped = [n for n in data["log"]["notes"] if n["kind"] == "malformed"]
    assert len(dropped) == 1
    assert dropped[0]["rows"] == 1
    assert "line 41: velD 'NaN' is not a finite number" in dropped[0]["message"]


@pytest.mark.slow
def test_the_replay_of_a_log_begun_in_free_fall_starts_falling(tmp_path, capsys):
    """A log begun 5 s after the exit: the scenario's header says the replay starts from the first fix, falling."""
    from paratrooper.logs.phases import find_phases
    from paratrooper.logs.tracks import read_track

    exit_t = find_phases(read_track(BASE)).exit.t
    lines = BASE.read_text(encoding="utf-8").splitlines()
    start = 2 + round((exit_t + 5.0) / 0.2)  # 5-Hz fixes after the header and units rows
    path = tmp_path / "late.CSV"
    path.write_text("\n".join(lines[:2] + lines[start:]) + "\n", encoding="utf-8")
    status, out, err = run(capsys, "fit", path, "--no-varying", "--no-bands", "--scenario-out", tmp_path / "s.toml")
    assert status == 0, err
    text = (tmp_path / "s.toml").read_text()
    assert "# The exit was before the log began: the replay starts at the first fix after it, already falling" in text


@pytest.mark.slow
def test_the_replay_of_a_belly_jump_logged_from_mid_fall_opens_when_the_log_does(tmp_path, capsys):
    """A belly jump (scipy's, tests/synthetic_tracks.py) logged from 8 s after its exit: the replay starts
    falling at the first fix's speed, so its deploy comes when the log's does; from level flight it lagged."""
    import re

    from tests.synthetic_tracks import kind_log, skydive

    legs = skydive("belly")
    whole = kind_log(legs)
    first = whole.exits[0] + 8.0
    log = kind_log(legs, first=first)
    path = tmp_path / "late.CSV"
    path.write_text(log.text, encoding="utf-8")
    status, out, err = run(capsys, "fit", path, "--no-varying", "--no-bands", "--scenario-out", tmp_path / "s.toml")
    assert status == 0, err
    text = (tmp_path / "s.toml").read_text()
    from paratrooper.logs.phases import find_phases
    from paratrooper.logs.tracks import read_track

    # the replay opens at the deploy's altitude as the log's phases find it: its time, from the first fix
    # (the replay's start), is the one to meet (it is within test_tracks_kinds' DEPLOY of the truth's)
    logged = find_phases(read_track(path)).deploy.t

    def deploy_time(scenario_text):
        (tmp_path / "r.toml").write_text(scenario_text, encoding="utf-8")
        status, out, err = run(capsys, "simulate", "--scenario", tmp_path / "r.toml", "--json", tmp_path / "r.json")
        assert status == 0, err
        return json.loads((tmp_path / "r.json").read_text())["deploy"]["t"]

    level = deploy_time(re.sub(r"(?m)^exit_descent_rate = .*$", "exit_descent_rate = 0.0", text))
    assert level - logged > 2.0  # the fall from level flight lags by the 8 s of speed it has not got
    assert deploy_time(text) == pytest.approx(logged, abs=0.5)


@pytest.mark.parametrize(("holdout", "left"), [("25", "6.2 s (32 fixes)"), ("1e308", "0.0 s (0 fixes)")])
def test_a_holdout_that_leaves_too_little_of_the_free_fall_is_bad_input(tmp_path, capsys, holdout, left):
    # the Loen jump falls 31.2 s at 5 Hz: 25 s held out leaves 6 s, under the 10 s a fit needs
    status, out, err = run(capsys, "fit", BASE, "--holdout", holdout, "--json", tmp_path / "f.json")
    assert status == 2
    assert err.strip().splitlines() == [
        "paratrooper: error: --holdout: must leave at least 10 s and 20 fixes of the 31.2-s free fall "
        f"(157 fixes) to fit, got {float(holdout):g} s, which leaves {left}"
    ]
    assert not (tmp_path / "f.json").exists()


def test_a_sensor_log_ending_before_the_opening_is_said():
    # its IMU load and barometer line were gone without a word
    from types import SimpleNamespace

    import numpy as np

    from paratrooper.cli.track import sensor_short

    opening = SimpleNamespace(peak_drag_g_imu=None, t_start=1147.0)
    short = SimpleNamespace(sensor=SimpleNamespace(imu_t=np.array([0.0, 1140.8])))
    assert sensor_short(short, SimpleNamespace(opening=opening)) == (
        "the sensor log ends at t = 1140.8 s, before the opening at 1147.0 s: no IMU load or barometer there"
    )
    whole = SimpleNamespace(sensor=SimpleNamespace(imu_t=np.array([0.0, 1300.0])))
    assert sensor_short(whole, SimpleNamespace(opening=opening)) is None


def test_an_output_onto_the_sensor_log_beside_a_track_is_refused(tmp_path, capsys):
    # measured before: track read SENSOR.CSV, then wrote its JSON over it (exit 0)
    from paratrooper.cli.main import main

    (tmp_path / "TRACK.CSV").write_text("$FLYS,1\n")
    sensor = tmp_path / "SENSOR.CSV"
    sensor.write_text("$FLYS,1\n")
    for command in ("track", "fit"):
        assert main([command, str(tmp_path / "TRACK.CSV"), "--json", str(sensor)]) == 2
        err = capsys.readouterr().err
        assert err.startswith("paratrooper: error: --json: ")
        assert err.endswith("is the input sensor log beside LOG: give another file\n")
    assert sensor.read_text() == "$FLYS,1\n"


# -- a ground higher than any land ------------------------------------------------------------------------


def raised(folder: Path, metres: float) -> Path:
    """BASE with every hMSL raised by `metres`: the same jump, its ground `metres` higher (about 7 m in BASE)."""
    lines = BASE.read_text(encoding="utf-8").splitlines()
    out = lines[:2]
    for line in lines[2:]:
        cells = line.split(",")
        cells[3] = f"{float(cells[3]) + metres:.3f}"
        out.append(",".join(cells))
    path = folder / "raised.CSV"
    path.write_text("\n".join(out) + "\n", encoding="utf-8")
    return path


GROUND_NOTE = (
    "          note: the ground elevation, 10006.9 m (landing), is higher than any land on Earth (8849 m, Everest): "
    "is the altitude above mean sea level?"
)


def test_track_notes_a_ground_higher_than_any_land(tmp_path, capsys):
    status, out, err = run(capsys, "track", raised(tmp_path, 10_000.0))
    assert status == 0, err
    assert GROUND_NOTE in out.splitlines()


def test_track_does_not_note_a_ground_on_earths_land(tmp_path, capsys):
    # raised by 8000 m, BASE lands at 8007 m: as high as land goes
    _, out, _ = run(capsys, "track", raised(tmp_path, 8_000.0))
    assert "higher than any land" not in out


def test_fit_notes_a_ground_higher_than_any_land_with_the_jump_it_fits(tmp_path):
    import io

    from paratrooper.cli.log_options import first_jump
    from paratrooper.logs.tracks import read_track

    stream = io.StringIO()
    first_jump(read_track(raised(tmp_path, 10_000.0)), stream)
    assert stream.getvalue().splitlines() == [GROUND_NOTE.replace("          note:", "  note:")]
