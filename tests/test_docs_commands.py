"""Every ``paratrooper ...`` command in the README's and the docs' bash blocks runs as written.

The commands are read from the pages themselves (a continued line joined, a
``#`` comment dropped), so that an option renamed or removed in the code, or
a page that describes an option the code refuses, fails here. Each parses in
the default suite; each runs, in a temporary folder that holds the
repository's ``examples`` and ``tests/data``, in the slow one. The few files a
page asks the reader to bring (a log of their own, a programme of turns, a
long sounding) are made by :data:`SUPPLIED`, as the page describes them.
"""

from __future__ import annotations

import csv
import re
import shlex
import shutil
from pathlib import Path

import numpy as np
import pytest

from paratrooper.cli.main import build_parser, main

from .conftest import ROOT

PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
BLOCK = re.compile(r"```(?:bash|sh|shell|console)\n(.*?)```", re.S)


def commands() -> list[tuple[str, list[str], str | None]]:
    """``(page:line, argv, output)`` of every command in the pages' bash and console blocks.

    A console block's command follows a ``$`` prompt, and the lines after it,
    up to the next prompt, are what the page says it prints (`output`, None
    in a bash block, which shows no output).
    """
    found = []
    for page in PAGES:
        text = page.read_text("utf-8")
        for match in BLOCK.finditer(text):
            first = text.count("\n", 0, match.start(1)) + 1
            lines = match.group(1).rstrip("\n").split("\n")
            console = match.group(0).startswith("```console")
            i = 0
            while i < len(lines):
                start, line = i, lines[i]
                if console and not line.startswith("$ "):
                    i += 1
                    continue
                line = line[2:] if console else line
                while line.rstrip().endswith("\\") and i + 1 < len(lines):
                    i += 1
                    line = line.rstrip()[:-1] + " " + lines[i].strip()
                i += 1
                output = None
                if console:
                    end = next((k for k in range(i, len(lines)) if lines[k].startswith("$ ")), len(lines))
                    output, i = "\n".join(lines[i:end]), end
                words = shlex.split(line, comments=True)
                if words and words[0] == "paratrooper":
                    found.append((f"{page.relative_to(ROOT)}:{first + start}", words[1:], output))
    return found


COMMANDS = commands()


def _sounding_rows(path: Path, rows: int) -> None:
    """The shipped sounding resampled at `rows` levels (wind_tables.md's long table)."""
    with open(ROOT / "examples" / "sounding.csv", encoding="utf-8") as f:
        table = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    header, data = table[0], np.array(table[1:], dtype=float)
    altitude = np.linspace(data[0, 0], data[-1, 0], rows)
    columns = [altitude, *(np.interp(altitude, data[:, 0], data[:, k]) for k in range(1, data.shape[1]))]
    np.savetxt(path, np.column_stack(columns), delimiter=",", header=",".join(header), comments="", fmt="%.6f")


def _synthetic_log(path: Path, seed: int) -> None:
    """A FlySight log of a belly free fall whose drag and wind are known (``synthetic_tracks``), noise from `seed`.

    Each seed's jump is on a day of its own: jumps at the same UTC time are one jump (``fit`` refuses them).
    """
    from .synthetic_tracks import synthetic_log

    text = synthetic_log(seed=seed).text
    assert "2024-08-03T" in text
    path.write_text(text.replace("2024-08-03T", f"2024-08-{3 + seed:02d}T"), encoding="utf-8")


def _synthetic_gpx(path: Path) -> None:
    """The same jump as a GPX track: positions and times, no velocities."""
    from paratrooper.logs.tracks import read_track

    from .test_tracks import gpx_text

    _synthetic_log(path.with_suffix(".CSV"), seed=4)
    track = read_track(path.with_suffix(".CSV"))
    fixes = {"utc": track.utc, "latitude": track.latitude, "longitude": track.longitude, "altitude": track.altitude}
    path.write_text(gpx_text(fixes), encoding="utf-8")


#: Files a page asks its reader to bring, and how the test makes each.
SUPPLIED = {
    # fit: "LOG.CSV" is the reader's own log; a shipped FlySight log stands in
    "LOG.CSV": lambda path: shutil.copy(ROOT / "tests" / "data" / "skyderby-loen-jump.CSV", path),
    # track and fit of several logs: one jumper's logs, a jumper's drag needing two belly free falls or more
    **{f"LOG{k}.CSV": (lambda path, k=k: _synthetic_log(path, seed=k)) for k in (1, 2, 3)},
    "track.gpx": _synthetic_gpx,
    # guidance: a programme of t,heading rows
    "turns.csv": lambda path: path.write_text("t,heading\n0,0\n10,180\n60,180\n65,270\n"),
    "sounding_2000_rows.csv": lambda path: _sounding_rows(path, 2000),
}


#: Files a page names that the test cannot make: such a command parses, and its run is skipped with the reason.
UNSUPPLIED = {
    "era5.nc": "the reader's own ERA5 file (the shipped excerpts do not cover the page's point and time)",
    "forecast.nc": "the reader's own forecast file (the shipped excerpts do not cover the page's point and time)",
    "air.csv": "the reader's own atmosphere table",
    "jump.toml": "the reader's own scenario",
    "ensemble.grib": "the reader's own ensemble forecast",
    "wind.csv": "the wind table that the page's weather command writes from the reader's own file",
    "tcp://scheduler-host:8786": "the reader's own Dask cluster",
}


def test_the_pages_have_commands():
    assert len(COMMANDS) >= 20
    assert {argv[0] for _, argv, _ in COMMANDS} >= {"simulate", "dispersion", "plan", "guide", "track", "fit", "size"}
    # a console block's command, after its prompt, with what the page says it prints
    shown = [(where, argv, output) for where, argv, output in COMMANDS if output is not None]
    assert [(where, argv) for where, argv, _ in shown] == [("docs/simulate.md:13", ["simulate"])]
    assert shown[0][2].startswith("jump 'report' (accurate fidelity)\nevent ")


def test_the_readme_shows_the_events_the_simulate_page_shows():
    # the simulate page's console block is run and compared (below); the README shows the same text
    readme = (ROOT / "README.md").read_text("utf-8")
    shown = re.search(r"`paratrooper simulate` prints the events:\n\n```text\n(.*?)\n```", readme, re.S)
    assert shown is not None
    assert shown.group(1) == next(output for where, _, output in COMMANDS if where == "docs/simulate.md:13")


def test_every_file_a_command_names_is_shipped_supplied_or_said_to_be_the_readers():
    # a file a page names that is neither in the repository nor made here is a command a reader cannot run
    written = ("--csv", "--json", "--scenario-out")  # a file that follows one is the command's output
    read = {
        w
        for _, argv, _ in COMMANDS
        for before, w in zip(["", *argv], argv)
        if re.fullmatch(r"[\w./-]+\.(?:csv|CSV|toml|nc|grib|gpx)", w) and before not in written
    }
    lost = {w for w in read if not (ROOT / w).exists() and w not in SUPPLIED and w not in UNSUPPLIED}
    assert lost == set()


@pytest.mark.parametrize(("where", "argv"), [c[:2] for c in COMMANDS], ids=[c[0] for c in COMMANDS])
def test_every_documented_command_parses(where, argv):
    try:
        build_parser().parse_args(argv)
    except SystemExit as exc:  # argparse refuses an option the page uses
        pytest.fail(f"{where}: paratrooper {shlex.join(argv)} is refused by the parser (status {exc.code})")


@pytest.mark.slow
@pytest.mark.parametrize(("where", "argv", "output"), COMMANDS, ids=[c[0] for c in COMMANDS])
def test_every_documented_command_runs_as_written(where, argv, output, tmp_path, monkeypatch, capsys, gekko_tmp):
    missing = [UNSUPPLIED[name] for name in argv if name in UNSUPPLIED]
    if missing:
        pytest.skip(f"{where} needs {missing[0]}")
    for folder in ("examples", "tests"):
        (tmp_path / folder).symlink_to(ROOT / folder)
    for name, make in SUPPLIED.items():
        if name in argv:
            make(tmp_path / name)
    monkeypatch.chdir(tmp_path)
    status = main(list(argv))
    out, err = capsys.readouterr()
    assert status == 0, f"{where}: status {status}: {err[-500:]}"
    if output is not None:  # the page shows what it prints
        assert out.rstrip("\n") == output, f"{where}: prints another text than the page shows"
