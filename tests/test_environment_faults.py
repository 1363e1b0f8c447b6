"""An environment the run cannot use (a backend matplotlib does not have, an open-files limit) is one line before any
work, or a machine's fault said as such; a file named with a newline is announced on one line."""

from __future__ import annotations

import errno
import os
import resource

import pytest

from paratrooper.cli.main import main
from paratrooper.cli.options import import_meanwhile
from paratrooper.errors import MachineError, machine_fault
from tests.test_reliability import run

SHORT = ["simulate", "--duration", "5", "--deploy-time", "2", "--quiet"]


def _paratrooper(args, env, tmp_path, preexec_fn=None):
    return run(args, env, tmp_path, preexec_fn=preexec_fn)


@pytest.mark.parametrize(
    "outputs",
    [["--json", "e.json", "--figures", "figs"], ["track", "LOG", "--json", "e.json", "--figures", "figs"]],
    ids=["simulate", "track"],
)
def test_a_backend_matplotlib_does_not_have_is_refused_before_any_work(tmp_path, subprocess_env, outputs):
    # measured before: simulate solved, wrote e.json and ended "internal error: ValueError: Key backend: 'bogus' is
    # not a valid value for backend ...", status 1; track wrote nothing and ended so too
    from tests.synthetic_tracks import synthetic_log

    if outputs[0] == "track":
        (tmp_path / "log.csv").write_text(synthetic_log().text, encoding="utf-8")
        args = ["track", "log.csv", *outputs[2:]]
    else:
        args = [*SHORT, *outputs]
    env = {**subprocess_env, "MPLBACKEND": "bogus"}
    done = _paratrooper(args, env, tmp_path)
    assert done.returncode == 2, done.stderr
    assert done.stderr.splitlines() == [
        "paratrooper: error: MPLBACKEND: 'bogus' is no backend of matplotlib: unset it, or name one of its backends, "
        "such as agg"
    ]
    assert sorted(os.listdir(tmp_path)) == (["log.csv"] if outputs[0] == "track" else [])


def test_a_run_that_draws_nothing_is_not_held_to_the_backend(tmp_path, subprocess_env):
    env = {**subprocess_env, "MPLBACKEND": "bogus"}
    done = _paratrooper([*SHORT, "--json", "e.json"], env, tmp_path)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "e.json").is_file()


def test_an_open_files_limit_under_a_solve_is_the_machines_one_line(tmp_path, subprocess_env):
    # measured before: "solve failed: jump 'custom': GEKKO solve failed: [Errno 24] Too many open files, in the free
    # fall from t = 0 s to 1 s", a failed solve of a jump that has none
    def limited() -> None:  # the interpreter's three streams and a few more: too few for apm's pipes
        resource.setrlimit(resource.RLIMIT_NOFILE, (6, 6))

    done = _paratrooper([*SHORT, "--json", "e.json"], subprocess_env, tmp_path, preexec_fn=limited)
    assert done.returncode == 1, done.stderr
    assert done.stderr.splitlines() == [
        "paratrooper: error: this process may open no more files (its open-files limit, ulimit -n): raise it"
    ]
    assert not (tmp_path / "e.json").exists()


@pytest.mark.parametrize("code", [errno.EMFILE, errno.ENFILE])
def test_no_more_files_is_a_machine_error(code):
    fault = machine_fault(OSError(code, os.strerror(code)))
    assert isinstance(fault, MachineError)
    assert "open no more files" in str(fault)


def test_an_import_begun_meanwhile_raises_its_own_error_when_waited_for(tmp_path, monkeypatch):
    # measured before: the thread's error was dropped, and the caller's own import found the modules it had half
    # loaded: "AttributeError: module 'matplotlib' has no attribute 'get_data_path'" where the open-files limit was met
    (tmp_path / "limited_module.py").write_text(
        "import errno, os\nraise OSError(errno.EMFILE, os.strerror(errno.EMFILE))\n", encoding="utf-8"
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    wait = import_meanwhile("limited_module")
    with pytest.raises(OSError, match="Too many open files") as info:
        wait()
    assert info.value.errno == errno.EMFILE


def test_a_file_named_with_a_newline_is_announced_on_one_line(tmp_path, monkeypatch, capsys):
    # measured before: "wrote n1" on one line and "n2.json" on the next
    monkeypatch.chdir(tmp_path)
    assert main([*SHORT, "--json", "n1\nn2.json"]) == 0
    assert capsys.readouterr().out.splitlines()[-1] == "wrote 'n1\\nn2.json'"
    assert (tmp_path / "n1\nn2.json").is_file()
    # a name of a backslash and an n is another file, and another line
    assert main([*SHORT, "--json", "n1\\nn2.json"]) == 0
    assert capsys.readouterr().out.splitlines()[-1] == "wrote 'n1\\\\nn2.json'"


@pytest.mark.parametrize(
    ("env", "line"),
    [
        (
            {"MPLBACKEND": "module://missing"},
            "paratrooper: error: MPLBACKEND: 'module://missing' cannot be loaded (No module named 'missing'): unset it, "
            "or name one of matplotlib's backends",
        ),
        (
            {"MPLBACKEND": "tkagg", "DISPLAY": ""},
            "paratrooper: error: --show: matplotlib has no window to show the figures in (its backend is 'agg': no "
            "display); write them with --figures DIR, or set MPLBACKEND to an interactive backend",
        ),
        (
            {"MPLBACKEND": "nbagg"},
            "paratrooper: error: --show: matplotlib has no window to show the figures in (its backend is 'nbagg': a "
            "notebook's, and a command line has no notebook); write them with --figures DIR, or set MPLBACKEND to an "
            "interactive backend",
        ),
        (
            {"MPLBACKEND": "module://matplotlib.backends.backend_agg"},
            "paratrooper: error: --show: matplotlib has no window to show the figures in (its backend is "
            "'module://matplotlib.backends.backend_agg': no display); write them with --figures DIR, or set "
            "MPLBACKEND to an interactive backend",
        ),
    ],
    ids=["missing-module", "no-display", "notebook", "file-module"],
)
def test_a_show_that_cannot_show_is_refused_before_any_work(tmp_path, subprocess_env, env, line):
    # measured before: module://missing printed the jump, then "internal error: ModuleNotFoundError"; tkagg without a
    # display fell back to agg in pyplot and showed nothing, status 0; nbagg printed IPython's reprs, status 0, and
    # Agg named by its module showed nothing, status 0
    done = _paratrooper([*SHORT, "--show"], {**subprocess_env, **env}, tmp_path)
    assert done.returncode == 2, done.stderr
    assert done.stderr.splitlines() == [line]
    assert done.stdout == ""


def test_a_local_cluster_under_an_open_files_limit_it_cannot_run_under_is_the_machines_line(tmp_path, subprocess_env):
    # measured before: under ulimit -n 24 "internal error: RuntimeError: Nanny failed to start"; under 12 the run
    # spun, deaf to SIGTERM, printing Dask's tracebacks
    pytest.importorskip("distributed")

    def limited() -> None:
        resource.setrlimit(resource.RLIMIT_NOFILE, (24, resource.getrlimit(resource.RLIMIT_NOFILE)[1]))

    args = ["dispersion", "--drag-law", "vector", "--vary", "wind-x=normal:2:1", "--samples", "4", "--quiet"]
    done = _paratrooper([*args, "--dask-local", "1", "--json", "d.json"], subprocess_env, tmp_path, limited)
    assert done.returncode == 1, done.stderr
    assert done.stderr.splitlines() == [
        "paratrooper: error: a local Dask cluster of 1 worker needs at least 64 open files, and this process may open "
        "24 (ulimit -n): raise it"
    ]
    assert not (tmp_path / "d.json").exists()


def test_an_output_refused_for_want_of_open_files_is_the_machines_line(tmp_path, monkeypatch):
    # measured before: "--figure: cannot write 'w.png': Too many open files", the file blamed for the machine's limit
    from paratrooper.io import files

    def refused(*args, **kwargs):
        raise OSError(errno.EMFILE, os.strerror(errno.EMFILE))

    monkeypatch.setattr(files, "_write", refused)
    with pytest.raises(MachineError, match=r"^this process may open no more files"):
        files.write_output(tmp_path / "w.png", lambda f: None, option="--figure")


# each a process of its own: module://os checks the refusal by default, the others (the same path) when slow ones run
@pytest.mark.parametrize(
    "backend",
    [
        pytest.param("module://", marks=pytest.mark.slow),
        "module://os",
        pytest.param("module://.x", marks=pytest.mark.slow),
    ],
)
def test_a_show_under_a_backend_module_that_is_none_is_refused_before_any_work(tmp_path, subprocess_env, backend):
    # measured before: "internal error: ValueError: Empty module name", "AttributeError: module 'os' has no attribute
    # 'FigureCanvas'", "TypeError: the 'package' argument is required ..."
    done = _paratrooper([*SHORT, "--show"], {**subprocess_env, "MPLBACKEND": backend}, tmp_path)
    assert done.returncode == 2, done.stderr
    (line,) = done.stderr.splitlines()
    assert line.startswith(f"paratrooper: error: MPLBACKEND: {backend!r} cannot be loaded (")


def test_a_name_that_looks_quoted_is_quoted_again_in_its_wrote_line(tmp_path, monkeypatch, capsys):
    # measured before: a file named 'x\n.json' (quotes, a backslash and an n) and one named x, a newline, .json both
    # gave "wrote 'x\n.json'"
    monkeypatch.chdir(tmp_path)
    assert main([*SHORT, "--json", "'x\\n.json'"]) == 0
    assert capsys.readouterr().out.splitlines()[-1] == "wrote \"'x\\\\n.json'\""


def test_a_path_object_of_bytes_is_refused_as_bytes_are():
    # measured before: pathlib's "argument should be a str object or an os.PathLike object returning str", naming
    # no parameter, from every reader
    from paratrooper import ParameterError
    from paratrooper.logs.tracks import read_track
    from paratrooper.scenario.file import load_jump

    class BytesPath(os.PathLike):
        def __fspath__(self):
            return b"s.toml"

    for reader, name in ((load_jump, "scenario"), (read_track, "path")):
        with pytest.raises(ParameterError, match=rf"^{name}: must be a file name \(a str or a path\), got BytesPath$"):
            reader(BytesPath())
