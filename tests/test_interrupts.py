"""Stop signals are never lost (not inside a fork, not by code that swallows them), and only where asked for."""

from __future__ import annotations

import importlib
import signal
import subprocess
import sys
import textwrap

import pytest

from paratrooper.errors import SolveError
from paratrooper.gekko import interrupts

cli_main = importlib.import_module("paratrooper.cli.main")  # the module (the package exports its main)

# A fork handler that a stop signal interrupts, as it may interrupt logging's own (which takes a
# lock before the fork and gives it back after): the signal comes while the handler runs.
FORK = """
import os, signal, subprocess, sys, time

def stop_during_fork():
    os.kill(os.getpid(), signal.SIGHUP)
    time.sleep(0.01)

os.register_at_fork(after_in_parent=stop_during_fork)
"""
HANDLERS = {
    "plain": (
        "def handler(signum, frame):\n    raise KeyboardInterrupt\n"
        "signal.signal(signal.SIGHUP, handler)\nsignal.signal(signal.SIGINT, handler)\n"
    ),
    # the package's handlers and fork hooks, as the command line installs them
    "package": "from paratrooper.gekko.interrupts import stop_signals\nstops = stop_signals()\nstops.__enter__()\n",
}


def _script(handler: str, body: str) -> str:
    return FORK + HANDLERS[handler] + textwrap.dedent(body)


def _run(script: str, subprocess_env) -> str:
    done = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, env=subprocess_env, timeout=60
    )
    assert done.returncode == 0, done.stderr
    return done.stdout.strip()


POPEN = """
try:
    subprocess.Popen(["true"], preexec_fn=os.getpid).wait()
    time.sleep(0.5)
    print("lost")
except KeyboardInterrupt:
    print("stopped")
"""


def test_a_plain_handler_loses_a_stop_that_comes_during_a_fork(subprocess_env):
    # the hazard the package guards against: Python drops an exception raised in a fork handler
    assert _run(_script("plain", POPEN), subprocess_env) == "lost"


def test_a_stop_that_comes_during_a_fork_is_raised_after_it(subprocess_env):
    assert _run(_script("package", POPEN), subprocess_env) == "stopped"


#: How the apm of the test below is started, and how its stop comes while it starts.
STARTS = {
    # the preexec_fn's fork runs the fork hooks: the stop comes from FORK's, inside the fork
    "preexec": "session._LAUNCHERS = (None, None)\n",
    # setpriv's vfork runs no Python in between: the stop comes as Popen returns, before the apm is known
    "setpriv": (
        "session._launcher()\n"  # its programs found first, by their own starts
        "popen = subprocess.Popen\n"
        "def stopped_popen(*args, **kwargs):\n"
        "    process = popen(*args, **kwargs)\n"
        "    os.kill(os.getpid(), signal.SIGHUP)\n"
        "    time.sleep(0.01)\n"
        "    return process\n"
        "session.subprocess.Popen = stopped_popen\n"
    ),
}


@pytest.mark.parametrize("start", list(STARTS))
def test_a_stop_during_the_fork_of_an_apm_is_raised_once_the_apm_is_known_and_killed(start, subprocess_env, tmp_path):
    from paratrooper.gekko import session

    if start == "setpriv" and session._probe("setpriv", "--pdeathsig") is None:
        pytest.skip("no setpriv with --pdeathsig here")
    fake = tmp_path / "apm"
    fake.write_text("#!/bin/sh\nexec /bin/sleep 30\n")  # an apm that would run for 30 s
    fake.chmod(0o755)
    body = f"""
    from paratrooper.gekko import session
    from paratrooper.gekko.settings import GekkoOptions

    session.apm_executable = lambda m: {str(fake)!r}
"""
    body += textwrap.indent(STARTS[start], "    ")
    body += """
    started = []
    known = session.GekkoSession._known
    session.GekkoSession._known = lambda self, process: (started.append(process), known(self, process))
    options = GekkoOptions(imode=3, nodes=2, tolerance=1e-6, max_time=60.0, max_iter=100)
    try:
        with session.GekkoSession(options, label="test") as s:
            x = s.gekko.Var(value=0.0)
            s.gekko.Equation(x == 1.0)
            s.solve()
            print("lost")
    except KeyboardInterrupt:
        print("stopped", len(started) == 1 and started[0].returncode == -signal.SIGKILL)
    """
    assert _run(_script("package", body), subprocess_env) == "stopped True"


@pytest.fixture
def stop_on_usr1():
    """`stop_signal` as SIGUSR1's handler (a signal pytest leaves alone), and no stop left afterwards."""
    before = signal.signal(signal.SIGUSR1, interrupts.stop_signal)
    interrupts.reset()
    yield
    signal.signal(signal.SIGUSR1, before)
    interrupts.reset()


def test_a_stop_is_raised_at_once_outside_a_fork(stop_on_usr1):
    with pytest.raises(KeyboardInterrupt):
        signal.raise_signal(signal.SIGUSR1)
    assert interrupts.requested()


def test_a_stop_inside_holding_is_raised_at_its_end(stop_on_usr1):
    reached = []

    def held() -> None:
        with interrupts.holding():
            signal.raise_signal(signal.SIGUSR1)
            reached.append("the rest of the block")

    with pytest.raises(KeyboardInterrupt):
        held()
    assert reached == ["the rest of the block"]


def test_a_swallowed_stop_starts_no_more_solves(stop_on_usr1):
    try:
        signal.raise_signal(signal.SIGUSR1)
    except BaseException:  # as GEKKO's bare except clauses do
        pass
    with pytest.raises(KeyboardInterrupt):
        interrupts.check()
    interrupts.reset()
    interrupts.check()  # forgotten: nothing raised


@pytest.mark.parametrize(("name", "status"), [("SIGINT", 130), ("SIGTERM", 143), ("SIGHUP", 129)])
def test_a_stop_gives_128_plus_its_signal(stop_on_usr1, name, status):
    with pytest.raises(KeyboardInterrupt):
        interrupts.stop_signal(getattr(signal, name), None)
    assert interrupts.exit_status() == status


def test_the_first_stop_gives_the_status(stop_on_usr1):
    for number in (signal.SIGTERM, signal.SIGINT):  # a Ctrl-C after a SIGTERM: still 143
        with pytest.raises(KeyboardInterrupt):
            interrupts.stop_signal(number, None)
    assert interrupts.exit_status() == 143


def test_an_error_that_follows_a_stop_ends_the_run_as_interrupted(monkeypatch, capsys):
    def swallowed_then_failed(args):
        try:
            signal.raise_signal(signal.SIGHUP)
        except BaseException:
            pass
        raise SolveError("apm: no results")

    handlers = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)}
    monkeypatch.setattr(cli_main, "run_simulate", swallowed_then_failed)
    try:
        status = cli_main.main(["simulate"])
        after = {s: signal.getsignal(s) for s in handlers}
    finally:
        for number, handler in handlers.items():
            signal.signal(number, handler)
    assert status == 129  # 128 + SIGHUP
    assert capsys.readouterr().err == "paratrooper: interrupted\n"
    assert not interrupts.requested()  # the next run in this process starts afresh
    assert after == handlers  # main puts back the handlers it found


def test_stop_signals_puts_back_the_handlers_and_nests(stop_on_usr1):
    numbers = sorted(interrupts.STOP_SIGNALS)
    before = [signal.getsignal(n) for n in numbers]
    with interrupts.stop_signals():
        assert [signal.getsignal(n) for n in numbers] == [interrupts.stop_signal] * len(numbers)
        with interrupts.stop_signals():
            interrupts.ignore_stop_signals()
            assert signal.getsignal(signal.SIGTERM) == signal.SIG_IGN
        assert signal.getsignal(signal.SIGTERM) == interrupts.stop_signal
    assert [signal.getsignal(n) for n in numbers] == before


def test_a_signal_ignored_on_entry_stays_ignored(stop_on_usr1):
    before = signal.signal(signal.SIGHUP, signal.SIG_IGN)  # as nohup starts a process
    try:
        with interrupts.stop_signals():
            inside = signal.getsignal(signal.SIGHUP)
            assert signal.getsignal(signal.SIGTERM) == interrupts.stop_signal
        after = signal.getsignal(signal.SIGHUP)
    finally:
        signal.signal(signal.SIGHUP, before)
    assert inside == signal.SIG_IGN
    assert after == signal.SIG_IGN


HOOKS = """
import os, signal
registered = []
register = os.register_at_fork

def counted(**hooks):
    if any((getattr(f, "__module__", None) or "").startswith("paratrooper") for f in hooks.values()):
        registered.append(hooks)
    register(**hooks)

os.register_at_fork = counted
import paratrooper
before = {n: signal.getsignal(n) for n in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)}
print(len(registered))
for _ in range(2):
    with paratrooper.stop_signals():
        print(len(registered), signal.getsignal(signal.SIGTERM) is not before[signal.SIGTERM])
print(len(registered), {n: signal.getsignal(n) for n in before} == before)
"""


def test_the_fork_hooks_are_registered_once_on_the_first_block_and_never_on_import(subprocess_env):
    assert _run(HOOKS, subprocess_env).split("\n") == ["0", "1 True", "1 True", "1 True"]


OUTSIDE = "with stop_signals():\n    pass\n" + POPEN  # in and out of a block, then the fork


def test_the_fork_hooks_do_nothing_outside_a_block(subprocess_env):
    # outside the block the plain handler is back and the hooks defer nothing: as without the package
    script = FORK + HANDLERS["plain"] + "from paratrooper.gekko.interrupts import stop_signals\n" + OUTSIDE
    assert _run(script, subprocess_env) == "lost"


def test_a_forked_child_that_runs_python_is_not_left_holding(subprocess_env):
    body = """
    import multiprocessing
    from paratrooper.gekko import interrupts

    def held(queue):
        queue.put(interrupts._held)

    if __name__ == "__main__":
        with interrupts.stop_signals():
            context = multiprocessing.get_context("fork")
            queue = context.Queue()
            child = context.Process(target=held, args=(queue,))
            child.start()
            print(queue.get(timeout=20))
            child.join()
    """
    assert _run(textwrap.dedent(body), subprocess_env) == "0"


def test_a_second_stop_during_a_dispersions_clean_up_keeps_the_first_stops_result(stop_on_usr1, monkeypatch):
    # `timeout` signals the process and then its group: the second stop came while the pool was shut down,
    # and lost the partial result and the running solves' folders
    from paratrooper.planning import dispersion
    from paratrooper.planning.dispersion import DispersionInterrupted, run_dispersion
    from paratrooper.planning.uncertainty import Normal
    from paratrooper.scenario.jump import Jump, Numerics

    taken = []
    take, cancel = dispersion._take, dispersion._cancel

    def take_then_stop(*args, **kwargs):
        take(*args, **kwargs)
        taken.append(1)
        if len(taken) == 2:
            signal.raise_signal(signal.SIGUSR1)  # the first stop, after two samples

    def cancel_then_stop(*args, **kwargs):
        signal.raise_signal(signal.SIGUSR1)  # the second, during the clean-up
        cancel(*args, **kwargs)

    monkeypatch.setattr(dispersion, "_take", take_then_stop)
    monkeypatch.setattr(dispersion, "_cancel", cancel_then_stop)
    jump = Jump(drag_law="vector", numerics=Numerics(fidelity="fast"))
    with pytest.raises(DispersionInterrupted) as stopped:
        run_dispersion(jump, {"wind_x": Normal(2.0, 1.0)}, 8, 1, workers=1)
    assert stopped.value.finished == 2
    assert len(stopped.value.result.status) == 2  # the two taken before the stop, kept


#: The tester's script: a SIGTERM after argv[1] seconds, inside stop_signals(), during three simulations.
SIGTERM_DURING_SIMULATE = """
import math, os, signal, sys, threading
import paratrooper as pt
jump = pt.Jump(drag_law="vector", wind_x=2.0, duration=math.inf)
threading.Timer(float(sys.argv[1]), lambda: os.kill(os.getpid(), signal.SIGTERM)).start()
try:
    with pt.stop_signals():
        for _ in range(3):
            pt.simulate(jump)
    print("no stop")
except BaseException as e:
    print("stopped by", type(e).__name__)
"""


@pytest.mark.slow
def test_a_sigterm_inside_stop_signals_at_any_moment_leaves_no_folder(subprocess_env, tmp_path):
    # measured before: 1 run of 40 (the tester: 2 of 75) left a folder, the stop raised inside shutil.rmtree
    # as a model closed; 30 runs at delays from 0.3 to 4 s, each with a temporary folder of its own
    import random

    draw = random.Random(28)
    left = []
    for k in range(30):
        folder = tmp_path / f"run{k}"
        folder.mkdir()
        delay = draw.uniform(0.3, 4.0)
        subprocess.run(
            [sys.executable, "-c", SIGTERM_DURING_SIMULATE, f"{delay:.3f}"],
            capture_output=True,
            env={**subprocess_env, "TMPDIR": str(folder)},
            timeout=300,
        )
        left += [f"{delay:.3f} s: {p.name}" for p in folder.iterdir()]
    assert left == []


def test_a_stop_while_a_sessions_folder_is_removed_is_raised_once_it_is_gone(stop_on_usr1, gekko_tmp, monkeypatch):
    # measured before: a SIGTERM inside stop_signals() that came while shutil.rmtree removed a closing
    # session's folder cut the removal short, and the folder (whole, or what apm had written) stayed
    import os
    import shutil

    from paratrooper.gekko import folders
    from paratrooper.gekko.session import GekkoSession
    from paratrooper.gekko.settings import GekkoOptions

    rmtree = shutil.rmtree

    def stopped_rmtree(*args, **kwargs):
        signal.raise_signal(signal.SIGUSR1)  # the stop, as the removal begins
        rmtree(*args, **kwargs)

    session = GekkoSession(GekkoOptions(imode=3, nodes=2, tolerance=1e-6, max_time=60.0, max_iter=100), label="test")
    monkeypatch.setattr(folders.shutil, "rmtree", stopped_rmtree)
    with pytest.raises(KeyboardInterrupt):
        session.close()
    assert not os.path.exists(session.folder)


def test_a_block_of_one_stop_raises_the_first_and_latches_the_rest():
    with interrupts.stop_signals(once=True):
        with pytest.raises(KeyboardInterrupt):
            interrupts.stop_signal(signal.SIGTERM, None)
        interrupts.stop_signal(signal.SIGINT, None)  # the second: not raised
        assert interrupts.exit_status() == 143
        with pytest.raises(KeyboardInterrupt):
            interrupts.check()  # still no more solves
    with interrupts.stop_signals():  # the library's own blocks raise every stop
        with pytest.raises(KeyboardInterrupt):
            interrupts.stop_signal(signal.SIGINT, None)
        with pytest.raises(KeyboardInterrupt):
            interrupts.stop_signal(signal.SIGINT, None)


def test_a_third_stop_after_a_dispersions_clean_up_keeps_its_partial_result(tmp_path, monkeypatch, capsys):
    # measured before (Ctrl-C pressed three times, 50 ms apart): the third stop came after the clean-up's held block,
    # before the command line ignored the signals: "paratrooper: interrupted", the CSV's samples never announced,
    # no JSON
    from paratrooper.cli.main import main
    from paratrooper.planning import dispersion

    taken = []
    take = dispersion._take

    def take_then_stop(*args, **kwargs):
        take(*args, **kwargs)
        taken.append(1)
        if len(taken) == 2:
            signal.raise_signal(signal.SIGINT)  # the first stop, after two samples

    class StoppedAgain(dispersion.DispersionInterrupted):
        def __init__(self, *args, **kwargs):
            super().__init__(*args, **kwargs)
            signal.raise_signal(signal.SIGINT)  # the third, once the clean-up is over

    monkeypatch.setattr(dispersion, "_take", take_then_stop)
    monkeypatch.setattr(dispersion, "DispersionInterrupted", StoppedAgain)
    monkeypatch.chdir(tmp_path)
    argv = ["dispersion", "--drag-law", "vector", "--vary", "wind-x=normal:2:1", "--samples", "8", "--seed", "1"]
    argv += ["--workers", "1", "--fidelity", "fast", "--quiet", "--csv", "d.csv", "--json", "d.json"]
    assert main(argv) == 130
    assert capsys.readouterr().err.splitlines() == [
        "paratrooper: interrupted after 2 of 8 samples; they are in d.csv (d.json says 'complete': false)"
    ]
    assert (tmp_path / "d.json").is_file()
