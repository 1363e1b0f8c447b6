"""One GEKKO session: the folder, the options, apm run by the session, the errors; and a library that leaves the process alone."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from gekko import GEKKO

from paratrooper.errors import SolveError
from paratrooper.gekko import folders, session
from paratrooper.gekko.session import PRIVATE_API, GekkoSession, NotConverged, SolveGroup, Stopped
from paratrooper.gekko.settings import GekkoOptions

#: A simulation of dx/dt = -x from x = 1 on 0..2 s: x = exp(-t). On 0.1-s elements the collocation's
#: error was measured at 9.6e-7 with 4 nodes and 3.1e-9 with 6.
DECAY = GekkoOptions(imode=4, nodes=6, tolerance=1e-10, max_time=60.0, max_iter=200)


#: A steady-state problem (IMODE 3) for the failures.
STEADY = GekkoOptions(imode=3, nodes=2, tolerance=1e-10, max_time=60.0, max_iter=200)


def gk_folders(folder: Path) -> list[str]:
    return [p.name for p in folder.iterdir() if "gk_model" in p.name]


def _decay(m: GEKKO):
    m.time = np.linspace(0.0, 2.0, 21)
    x = m.Var(value=1.0)
    m.Equation(x.dt() == -x)
    return x


def test_every_private_name_the_session_uses_is_on_a_gekko_model(gekko_tmp):
    # GEKKO has no public call that writes a model's files without solving it: the session uses
    # these, and a gekko release that renames one fails here rather than in a user's run
    m = GEKKO(remote=False)
    try:
        missing = [name for name in PRIVATE_API if not hasattr(m, name)]
    finally:
        m.cleanup()
    assert missing == []


def test_a_session_solves_as_gekko_does_and_as_the_closed_form_says(gekko_tmp):
    with GekkoSession(DECAY, label="decay") as s:
        x = _decay(s.gekko)
        solve_time = s.solve()
        ours = np.array(list(x.value), dtype=float)
        # the time apm printed for this solve: GEKKO's default SOLVETIME (1.0) would pass a bare >= 0
        printed = float(re.search(r"Solution time\s*:\s*(\S+)", s.output).group(1))
        read = {name: s.gekko.options.__dict__[name] for name in ("APPSTATUS", "SOLVESTATUS", "OBJFCNVAL")}
    assert solve_time == printed
    m = GEKKO(remote=False)  # GEKKO's own solve of the same model, which reads options.json
    try:
        DECAY.apply(m)
        y = _decay(m)
        m.solve(disp=False)
        theirs = np.array(list(y.value), dtype=float)
        written = {name: m.options.__dict__[name] for name in read}
    finally:
        m.cleanup()
    np.testing.assert_array_equal(ours, theirs)
    assert read == written
    np.testing.assert_allclose(ours, np.exp(-np.linspace(0.0, 2.0, 21)), rtol=0, atol=1e-8)
    assert gk_folders(gekko_tmp) == []


def test_a_model_of_plain_variables_writes_no_options_back_and_one_with_an_fv_reads_them(gekko_tmp):
    with GekkoSession(DECAY, label="plain") as s:
        _decay(s.gekko)
        s.solve()
        folder = Path(s.gekko._path)
        assert not (folder / "options.json").exists()  # DBS_WRITE = 0: nothing to read back
        assert (folder / "results.json").exists()
        assert s.gekko.options.APPSTATUS == 1
    with GekkoSession(DECAY, label="with an FV") as s:
        m = s.gekko
        m.time = np.linspace(0.0, 2.0, 21)
        x = m.Var(value=1.0)
        rate = m.FV(value=0.5)  # dx/dt = -0.5 x: exp(-t/2), and the FV's NEWVAL comes from options.json
        m.Equation(x.dt() == -rate * x)
        s.solve()
        written = json.loads((Path(m._path) / "options.json").read_text())
        assert written["APM"]["APPSTATUS"] == 1
        assert float(rate.NEWVAL) == 0.5
        np.testing.assert_allclose(list(x.value), np.exp(-0.5 * np.linspace(0.0, 2.0, 21)), rtol=0, atol=1e-7)


def test_the_options_are_set_from_the_one_settings_type(gekko_tmp):
    options = GekkoOptions(
        imode=5,
        nodes=3,
        tolerance=1e-7,
        max_time=12.0,
        max_iter=34,
        solver_options=("max_iter 1",),
        ev_type=2,
        time_shift=0,
    )
    with GekkoSession(options, label="options") as s:
        o = s.gekko.options
        got = (o.IMODE, o.NODES, o.RTOL, o.OTOL, o.MAX_TIME, o.MAX_ITER, o.EV_TYPE, o.TIME_SHIFT, o.SOLVER)
        assert got == (5, 3, 1e-7, 1e-7, 12.0, 34, 2, 0, 3)
        assert s.gekko.solver_options == ["max_iter 1"]
        assert s.gekko._remote is False


def test_the_folder_is_named_after_the_process_and_removed_whatever_happens(gekko_tmp):
    with GekkoSession(DECAY, label="named") as s:
        match = folders.FOLDER.search(os.path.basename(s.folder))
        assert match is not None
        assert int(match.group(1)) == os.getpid()
    assert not os.path.exists(s.folder)
    with pytest.raises(KeyboardInterrupt):
        with GekkoSession(DECAY, label="interrupted") as s:
            raise KeyboardInterrupt
    assert gk_folders(gekko_tmp) == []


def test_a_failure_is_one_line_with_the_reason_and_leaves_no_folder(gekko_tmp):
    with GekkoSession(STEADY, label="impossible") as s:
        x = s.gekko.Var(value=1.0)
        s.gekko.Equation(x**2 == -1.0)  # no real solution
        with pytest.raises(NotConverged) as info:
            s.solve(where="in a test")
    assert str(info.value) == f"impossible: {session.NOT_CONVERGED}, in a test"
    assert gk_folders(gekko_tmp) == []


def test_a_limit_is_a_solve_error_that_says_which(gekko_tmp):
    limited = GekkoOptions(imode=3, nodes=2, tolerance=1e-10, max_time=60.0, max_iter=1)
    with GekkoSession(limited, label="limited") as s:
        x = s.gekko.Var(value=1.0, lb=0.5)
        s.gekko.Equation(x**3 + x == 5.0)
        with pytest.raises(SolveError) as info:
            s.solve()
    assert not isinstance(info.value, NotConverged)  # a limit the user set: no retry
    assert str(info.value) == "limited: no solution within the iteration limit of 1 (max_iter)"


def _fake_apm(folder: Path, seconds: float) -> str:
    fake = folder / "apm"
    fake.write_text(f"#!/bin/sh\nexec /bin/sleep {seconds}\n")
    fake.chmod(0o755)
    return str(fake)


@pytest.mark.skipif(os.name != "posix", reason="a shell script as apm")
def test_an_apm_past_its_time_limit_is_killed(gekko_tmp, tmp_path, monkeypatch):
    monkeypatch.setattr(session, "apm_executable", lambda m: _fake_apm(tmp_path, 30))
    short = GekkoOptions(imode=4, nodes=2, tolerance=1e-6, max_time=0.3, max_iter=10)
    began = time.monotonic()
    with GekkoSession(short, label="slow") as s:
        _decay(s.gekko)
        with pytest.raises(SolveError, match=r"^slow: no solution within the time limit of 0\.3 s"):
            s.solve()
    assert time.monotonic() - began < 10.0
    assert gk_folders(gekko_tmp) == []


@pytest.mark.skipif(os.name != "posix", reason="a shell script as apm")
def test_an_apm_killed_from_outside_is_a_solve_error_and_prints_nothing(gekko_tmp, tmp_path, monkeypatch, capfd):
    # measured before: GEKKO's load_results printed "Error: 'results.json' not found" onto stdout
    fake = tmp_path / "apm"
    fake.write_text("#!/bin/sh\nkill -KILL $$\n")  # the out-of-memory killer's way
    fake.chmod(0o755)
    monkeypatch.setattr(session, "apm_executable", lambda m: str(fake))
    with GekkoSession(DECAY, label="killed") as s:
        _decay(s.gekko)
        with pytest.raises(SolveError, match="^killed: "):
            s.solve()
    assert capfd.readouterr().out == ""
    assert gk_folders(gekko_tmp) == []


@pytest.mark.skipif(os.name != "posix", reason="a shell script as apm")
def test_a_group_that_stops_kills_its_running_apm(gekko_tmp, tmp_path, monkeypatch):
    monkeypatch.setattr(session, "apm_executable", lambda m: _fake_apm(tmp_path, 30))
    group = SolveGroup()
    outcome: list[BaseException] = []

    def solve() -> None:
        try:
            with GekkoSession(DECAY, label="grouped", group=group) as s:
                _decay(s.gekko)
                s.solve()
        except BaseException as exc:
            outcome.append(exc)

    worker = threading.Thread(target=solve)
    worker.start()
    deadline = time.monotonic() + 20
    while not group._running and time.monotonic() < deadline:
        time.sleep(0.01)
    assert group._running  # its apm is under way
    group.stop()
    worker.join(timeout=20)
    assert len(outcome) == 1
    assert isinstance(outcome[0], Stopped)
    with pytest.raises(Stopped):  # a stopped group starts no more solves
        with GekkoSession(DECAY, label="after", group=group) as s:
            s.solve()
    assert gk_folders(gekko_tmp) == []


ALONE = """
import json, os, signal, sys

registered = []
register = os.register_at_fork

def counted(**hooks):
    registered.append(sorted(str(f) for f in hooks.values()))
    return register(**hooks)

# what a notebook may have loaded before: the package must leave each as it found it
import concurrent.futures, logging, subprocess, tempfile, threading, warnings
import numpy, scipy, gekko, gekko.gekko
import ambiance  # a dependency whose import sets scipy's own warning filters: theirs, not the package's
# and used: the standard library's own lazy caches (the temporary folder's name, the thread pool) filled
tempfile.TemporaryDirectory().cleanup()
concurrent.futures.ThreadPoolExecutor(1).shutdown()
os.register_at_fork = counted
watched = [m for name, m in sorted(sys.modules.items()) if name.split(".")[0] in
           ("gekko", "numpy", "scipy", "subprocess", "signal", "os", "tempfile", "threading", "logging",
            "concurrent", "warnings", "multiprocessing", "shutil", "sys")]
def namespace(module):
    return {k: id(v) for k, v in vars(module).items() if not isinstance(v, type(os)) and k != "__warningregistry__"}
before = [namespace(m) for m in watched]
handlers = {n: signal.getsignal(n) for n in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP, signal.SIGUSR1)}
numpy_errors, filters = numpy.geterr(), list(warnings.filters)

import paratrooper
paratrooper.simulate(paratrooper.REPORT_JUMP)
if "guide" in sys.argv:
    from paratrooper.physics.glide import MC6
    paratrooper.guide(paratrooper.Flight.opening(MC6, 300.0), (100.0, 50.0))
if "fit" in sys.argv:
    from paratrooper.logs.phases import find_phases
    from paratrooper.logs.tracks import read_track
    from paratrooper.logs.fit import fit_freefall, segment
    track = read_track(sys.argv[-1])
    phases = find_phases(track)
    fit_freefall(track, *segment(phases.exit.t, phases.deploy.t), band_height=None, varying=False, stderr=False)

changed = [m.__name__ for m, b in zip(watched, before) if {k: v for k, v in namespace(m).items() if k in b} != b
           or set(namespace(m)) - set(b)]
print(json.dumps({
    "fork hooks": registered,
    "handlers": {n: signal.getsignal(n) is h for n, h in handlers.items()} == {n: True for n in handlers},
    "gekko's subprocess": sys.modules["gekko.gekko"].subprocess is subprocess,
    "changed modules": changed,
    "numpy errors": numpy.geterr() == numpy_errors,
    "warnings": list(warnings.filters) == filters,
    "threads": threading.active_count(),
}))
"""


@pytest.mark.parametrize(
    "calls", [("simulate",), pytest.param(("simulate", "guide", "fit"), marks=pytest.mark.slow)], ids="+".join
)
def test_the_library_leaves_the_process_as_it_found_it(calls, subprocess_env, gekko_tmp):
    log = Path(__file__).parent / "data" / "skyderby-loen-jump.CSV"  # a real free fall (tests/data/README.md)
    done = subprocess.run(
        [sys.executable, "-c", ALONE, *calls, str(log)], capture_output=True, text=True, env=subprocess_env, timeout=300
    )
    assert done.returncode == 0, done.stderr
    import json

    found = json.loads(done.stdout.splitlines()[-1])
    assert found["fork hooks"] == []
    assert found["handlers"] is True
    assert found["gekko's subprocess"] is True
    assert found["changed modules"] == []
    assert found["numpy errors"] is True
    assert found["warnings"] is True
    assert found["threads"] == 1
    assert gk_folders(gekko_tmp) == []


def _signal_bits(line: str) -> set[int]:
    """The signal numbers of a SigIgn/SigBlk line of /proc/PID/status (a hexadecimal mask)."""
    mask = int(line.split(":")[1], 16)
    return {n for n in range(1, 65) if mask & (1 << (n - 1))}


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="/proc/PID/status is Linux's")
@pytest.mark.parametrize(
    ("case", "launcher"),
    [
        ("default", "setpriv"),
        ("SIGHUP ignored", "setpriv"),  # as under nohup: env --default-signal between setpriv and apm
        ("SIGHUP ignored", "preexec"),  # without setpriv (or env), the child resets it itself
        ("SIGHUP blocked", "setpriv"),  # blocked in this thread: a preexec_fn unblocks it in the child
    ],
)
def test_apm_starts_with_its_stop_signals_at_their_defaults(case, launcher, gekko_tmp, tmp_path, monkeypatch):
    """Whichever way apm is started, its stop signals are neither ignored nor blocked, and it is the child itself."""
    import signal

    if launcher == "setpriv" and session._probe("setpriv", "--pdeathsig") is None:
        pytest.skip("no setpriv with --pdeathsig here")
    if launcher == "preexec":
        monkeypatch.setattr(session, "_LAUNCHERS", (None, None))
    status = tmp_path / "status"
    fake = tmp_path / "apm"
    # shell builtins only: apm runs with PATH its folder
    fake.write_text(
        f"#!/bin/sh\necho $PPID > {status}.parent\n"
        f'while read -r k v; do case $k in SigIgn:|SigBlk:) echo "$k$v";; esac; done < /proc/$$/status > {status}\n'
    )
    fake.chmod(0o755)
    monkeypatch.setattr(session, "apm_executable", lambda m: str(fake))
    before = signal.signal(signal.SIGHUP, signal.SIG_IGN) if case == "SIGHUP ignored" else None
    mask = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGHUP}) if case == "SIGHUP blocked" else None
    try:
        with GekkoSession(STEADY, label="fake") as s:
            x = s.gekko.Var(value=0.0)
            s.gekko.Equation(x == 1.0)
            with pytest.raises(SolveError):  # the fake writes no results
                s.solve()
    finally:
        if before is not None:
            signal.signal(signal.SIGHUP, before)
        if mask is not None:
            signal.pthread_sigmask(signal.SIG_SETMASK, mask)
    lines = dict(line.split(":", 1) for line in status.read_text().splitlines())
    stops = {int(n) for n in session.interrupts.STOP_SIGNALS}
    assert _signal_bits(f"x:{lines['SigIgn']}") & stops == set()
    assert _signal_bits(f"x:{lines['SigBlk']}") & stops == set()
    assert int((tmp_path / "status.parent").read_text()) == os.getpid()  # apm itself, not a launcher, is the child
    assert gk_folders(gekko_tmp) == []


@pytest.mark.skipif(os.name != "posix", reason="the fake apm is a shell script")
def test_apm_runs_with_gekkos_path_and_its_run_time_settings(gekko_tmp, tmp_path, monkeypatch):
    """apm's environment is GEKKO's (PATH its folder) and its run-time libraries' settings, nothing of this process's."""
    monkeypatch.setenv("PARATROOPER_TEST_LEAK", "1")
    seen = tmp_path / "environment"
    fake = tmp_path / "apm"
    fake.write_text(f"#!/bin/sh\nexport -p > {seen}\n")  # a shell builtin: apm runs with PATH its folder
    fake.chmod(0o755)
    monkeypatch.setattr(session, "apm_executable", lambda m: str(fake))
    with GekkoSession(STEADY, label="fake") as s:
        x = s.gekko.Var(value=0.0)
        s.gekko.Equation(x == 1.0)
        folder = s.folder
        with pytest.raises(SolveError):  # the fake writes no results
            s.solve()
    exported = dict(re.findall(r"^export (\w+)='?(.*?)'?$", seen.read_text(encoding="utf-8"), flags=re.MULTILINE))
    assert exported.get("FORT_BUFFERED") == "TRUE", exported
    tunables = set(exported.get("GLIBC_TUNABLES", "").split(":"))
    assert tunables == {
        "glibc.malloc.hugetlb=1",
        "glibc.malloc.top_pad=16777216",
        "glibc.malloc.trim_threshold=268435456",
    }, exported
    assert exported.get("PATH") == folder, exported
    assert "PARATROOPER_TEST_LEAK" not in exported, exported


def test_apms_run_time_settings_change_no_number_of_a_solve(gekko_tmp, monkeypatch):
    """The same dynamic model solved with and without APM_ENVIRONMENT's settings: the same values to the bit."""

    def decay() -> tuple[list[float], list[float]]:
        with GekkoSession(DECAY, label="decay") as s:
            m = s.gekko
            m.time = np.linspace(0.0, 2.0, 21)
            y = m.Var(value=1.0)
            z = m.Var(value=0.0)
            m.Equation(y.dt() == -0.7 * y * (1.0 + z))
            m.Equation(z.dt() == y)
            s.solve()
            return list(y.value), list(z.value)

    buffered = decay()
    monkeypatch.setattr(session, "APM_ENVIRONMENT", {})
    plain = decay()
    assert buffered == plain
    assert gk_folders(gekko_tmp) == []


def test_results_with_an_infinity_are_sanitized_as_gekko_does_and_only_they(tmp_path):
    # GEKKO rewrites APMonitor's Inf as NaN before json reads the file; the session asks it to only when
    # the letters are there (its regular expressions cost about 1 ms a solve)
    m = GEKKO(remote=False)
    try:
        folder = Path(m._path)
        (folder / "results.json").write_text('{"time": [0.0, 1.0], "v1": [1.0, Inf], "v2": [+Inf, 2.0]}')
        assert session._infinite(str(folder))
        m._sanitize_results_json()
        values = json.loads((folder / "results.json").read_text())
        assert np.isnan(values["v1"][1]), values
        assert np.isnan(values["v2"][0]), values
        assert not session._infinite(str(folder))
        (folder / "results.json").write_text('{"time": [0.0, 1.0], "v1": [1.0, 2.0]}')
        assert not session._infinite(str(folder))
        (folder / "results.json").unlink()
        assert not session._infinite(str(folder))  # no results: left to GEKKO's loading, as before
    finally:
        import shutil

        shutil.rmtree(m._path, ignore_errors=True)


#: A model built and solved, and never closed: the count of this process's run folders while it lives.
UNCLOSED = """
import os, tempfile
import paratrooper as pt
model = pt.build_report_model(pt.REPORT_JUMP)
pt.solve(model)
print(len([name for name in os.listdir(tempfile.gettempdir()) if "gk_model" in name]))
"""


def test_a_model_never_closed_leaves_no_folder_once_the_interpreter_exits(subprocess_env, gekko_tmp):
    # measured before: the folder of a model held in a variable (a notebook's) stayed in TMPDIR for good
    done = subprocess.run(
        [sys.executable, "-c", UNCLOSED], capture_output=True, text=True, env=subprocess_env, timeout=120
    )
    assert done.stdout.split() == ["1"]  # the folder was there while the model lived
    assert sorted(p.name for p in gekko_tmp.iterdir()) == []


def test_a_model_dropped_unclosed_has_its_folder_removed(gekko_tmp):
    # measured before: after `del model` and gc.collect() the folder was still there
    import gc

    from paratrooper import REPORT_JUMP, build_report_model

    model = build_report_model(REPORT_JUMP)
    path = model.session.folder
    del model
    gc.collect()
    assert not os.path.exists(path)


def test_a_stop_as_a_models_block_begins_leaves_no_folder(gekko_tmp, monkeypatch):
    # a stop signal is raised between bytecodes: one that came after build_model returned but before the
    # caller's `with` block took the model (on entering JumpModel.__enter__) left its folder
    import gc

    from paratrooper import REPORT_JUMP, simulate
    from paratrooper.gekko.build import JumpModel

    def stopped(self):
        raise KeyboardInterrupt

    monkeypatch.setattr(JumpModel, "__enter__", stopped)
    try:
        simulate(REPORT_JUMP)
    except KeyboardInterrupt:
        pass
    gc.collect()
    assert gk_folders(gekko_tmp) == []


#: A model's process forks a child that exits through the interpreter's end (its atexit handlers run).
FORKED = """
import os, sys
import paratrooper as pt
model = pt.build_report_model(pt.REPORT_JUMP)
child = os.fork()
if child == 0:
    sys.exit(0)
os.waitpid(child, 0)
print(os.path.exists(model.session.folder))
model.close()
"""


@pytest.mark.skipif(not hasattr(os, "fork"), reason="os.fork is POSIX's")
def test_a_forked_child_leaves_its_parents_folders_alone(subprocess_env, gekko_tmp):
    # the child holds copies of the parent's models: their removal at its exit is not its to make
    done = subprocess.run(
        [sys.executable, "-c", FORKED], capture_output=True, text=True, env=subprocess_env, timeout=120
    )
    assert done.stdout.split() == ["True"]
