"""A file-size limit (``ulimit -f``) or a full disk under the solver's files is the machine's, said as such.

It was a solve that failed "killed by signal 25" (apm's SIGXFSZ), or, at a
limit a little larger, a solve re-solved piece by piece ten times as slowly
without a word, and in a dispersion "no sample of 4 landed".
"""

from __future__ import annotations

import errno
import os
import resource
import subprocess
import sys

import pytest

from paratrooper.errors import MachineError
from paratrooper.gekko import session as session_module
from paratrooper.gekko.session import GekkoSession
from paratrooper.gekko.settings import GekkoOptions

LIMIT = "the solver's files exceed this process's file-size limit (ulimit -f): raise it, or run without it"


def test_a_file_size_limit_under_a_simulate_is_one_line_and_exit_status_1(tmp_path, subprocess_env):
    def limited() -> None:  # 8 KiB: GEKKO's model files are larger
        resource.setrlimit(resource.RLIMIT_FSIZE, (8192, resource.RLIM_INFINITY))

    done = subprocess.run(
        [sys.executable, "-m", "paratrooper", "simulate", "--quiet", "--json", str(tmp_path / "o.json")],
        capture_output=True,
        text=True,
        env=subprocess_env,
        preexec_fn=limited,
        timeout=120,
    )
    assert done.returncode == 1, done.stderr
    assert done.stderr.splitlines() == [f"paratrooper: error: {LIMIT}"]
    assert not (tmp_path / "o.json").exists()


@pytest.mark.parametrize(
    ("code", "words"), [(errno.EFBIG, LIMIT), (errno.ENOSPC, "no room for the solver's files in ")]
)
def test_a_solve_whose_files_find_no_room_raises_a_machine_error_and_leaves_no_folder(
    monkeypatch, gekko_tmp, code, words
):
    def refused(self):
        raise OSError(code, os.strerror(code))

    monkeypatch.setattr(session_module.GekkoSession, "_run", refused)
    with GekkoSession(GekkoOptions(imode=3, nodes=2, tolerance=1e-6, max_time=60.0, max_iter=100), label="t") as s:
        s.gekko.Var(value=1.0)
        with pytest.raises(MachineError) as info:
            s.solve()
    assert str(info.value).startswith(words)
    assert not os.path.exists(s.folder)


def test_a_dispersion_under_a_file_size_limit_ends_with_it_and_keeps_no_csv(monkeypatch, tmp_path):
    from paratrooper import Jump, Numerics, run_dispersion
    from paratrooper.planning.uncertainty import Normal

    def refused(self):
        raise OSError(errno.EFBIG, os.strerror(errno.EFBIG))

    monkeypatch.setattr(session_module.GekkoSession, "_run", refused)
    csv = tmp_path / "d.csv"
    jump = Jump(numerics=Numerics(fidelity="fast"))
    with pytest.raises(MachineError, match="file-size limit"):
        run_dispersion(jump, {"mass": Normal(80.0, 5.0)}, n=3, rng=1, csv_path=csv, workers=1)
    assert not csv.exists()


def test_no_usable_temporary_folder_is_a_machine_error_naming_the_folders_tried(monkeypatch, gekko_tmp):
    # measured before (ulimit -f 0): "internal error: FileNotFoundError: [Errno 2] No usable temporary directory"
    import tempfile

    def none_usable(*args, **kwargs):
        raise FileNotFoundError(errno.ENOENT, "No usable temporary directory found in ['/tmp', '/var/tmp']")

    monkeypatch.setattr(tempfile, "mkdtemp", none_usable)
    with pytest.raises(MachineError, match=r"^no temporary folder can be written \(a file-size limit"):
        GekkoSession(GekkoOptions(imode=3, nodes=2, tolerance=1e-6, max_time=60.0, max_iter=100), label="t")


def test_a_solve_that_fails_on_a_full_disk_is_the_disks(monkeypatch, gekko_tmp):
    # measured before (a 64 KB TMPDIR): "GEKKO solve failed: Expecting value: line 1 column 1 (char 0)", apm's
    # results left empty, its error saying nothing of the disk
    def empty_results(self):
        raise ValueError("Expecting value: line 1 column 1 (char 0)")

    monkeypatch.setattr(session_module.GekkoSession, "_run", empty_results)
    monkeypatch.setattr(session_module, "_disk_full", lambda folder: True)
    with GekkoSession(GekkoOptions(imode=3, nodes=2, tolerance=1e-6, max_time=60.0, max_iter=100), label="t") as s:
        s.gekko.Var(value=1.0)
        with pytest.raises(MachineError, match=r"^no room for the solver's files in .*: No space left on device$"):
            s.solve()


def test_a_disk_with_room_is_not_full(tmp_path):
    assert not session_module._disk_full(str(tmp_path))


def test_a_weather_file_read_without_a_usable_temporary_folder_is_the_machines(monkeypatch):
    # measured before (ulimit -f 0): "cannot read ... as NetCDF, it may be truncated or corrupted: [Errno 2] No usable
    # temporary directory found", exit status 2, of a file that was whole
    from paratrooper.weather import grids

    unusable = FileNotFoundError(errno.ENOENT, "No usable temporary directory found in ['/tmp']")
    with pytest.raises(MachineError, match=r"^no temporary folder can be written \("):
        grids._unreadable(grids.Path("f.nc"), "NetCDF", unusable)
