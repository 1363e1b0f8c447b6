import matplotlib.pyplot as plt
import pytest

from paratrooper import REPORT_JUMP, ParameterError, simulate
from paratrooper.plotting import plot_position, plot_trajectory, plot_velocity, save_figures


@pytest.fixture(scope="module")
def result():
    return simulate(REPORT_JUMP)


@pytest.mark.parametrize(
    ("plot", "ylabel"),
    [(plot_trajectory, "altitude y [m]"), (plot_position, "position [m]"), (plot_velocity, "velocity [m/s]")],
)
def test_plots_draw_into_given_axes(result, plot, ylabel):
    fig, ax = plt.subplots()
    drawn = plot(result, ax=ax)
    assert drawn["ax"] is ax
    assert ax.get_ylabel() == ylabel
    assert "[" in ax.get_xlabel()
    assert ax.get_legend() is not None
    assert [line for line in drawn["lines"] if line not in ax.lines] == []
    plt.close(fig)


def test_trajectory_marks_deploy(result):
    drawn = plot_trajectory(result)
    marker = drawn["markers"][0]
    assert tuple(marker.get_xdata()) == (result.deploy.x,)
    assert tuple(marker.get_ydata()) == (result.deploy.y,)


def test_a_plot_without_axes_is_pyplots_when_the_caller_uses_pyplot(result):
    # a bare figure: plot_trajectory(result) in a notebook showed nothing, and plt.show() nothing either
    drawn = plot_velocity(result)
    assert drawn["ax"].figure.number in plt.get_fignums()
    plt.close(drawn["ax"].figure)


def test_plots_without_pyplot_loaded_do_not_load_it(tmp_path):
    # the command line writes its figures: pyplot, which keeps every figure it is given, is not loaded
    import subprocess
    import sys

    code = (
        "import sys, paratrooper as pt\n"
        "from paratrooper.plotting import plot_trajectory\n"
        "plot_trajectory(pt.simulate(pt.Jump(numerics=pt.Numerics('fast'))))\n"
        "print('matplotlib.pyplot' in sys.modules)\n"
    )
    import os

    env = dict(os.environ, TMPDIR=str(tmp_path), MPLBACKEND="Agg")
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=120, cwd=tmp_path, check=True, env=env
    )
    assert out.stdout == "False\n"


def test_figures_written_are_not_left_for_pyplot_to_show(result, tmp_path):
    before = plt.get_fignums()
    save_figures(result, tmp_path / "figs")
    assert plt.get_fignums() == before


@pytest.mark.parametrize("fmt", ["png", "svg", "pdf"])
def test_save_figures(result, tmp_path, fmt):
    paths = save_figures(result, tmp_path / "figs", fmt=fmt)
    names = ["trajectory", "position", "velocity", "opening"]
    assert [p.name for p in paths] == [f"{n}.{fmt}" for n in names]
    assert [(p.name, p.stat().st_size) for p in paths if p.stat().st_size <= 1000] == []


def test_save_figures_rejects_unknown_format(result, tmp_path):
    with pytest.raises(ParameterError, match="^fmt: must be one of png, svg, pdf"):
        save_figures(result, tmp_path, fmt="jpg")


def test_opening_plot_marks_the_peak(result):
    from paratrooper.plotting import plot_opening

    drawn = plot_opening(result)
    marker = drawn["markers"][0]
    assert tuple(marker.get_ydata()) == (result.opening.peak_force,)
    assert drawn["ax"].get_ylabel() == "drag force [N]"


@pytest.mark.parametrize(("command", "option"), [("dispersion", "--figure"), ("weather", "--figure")])
def test_a_figure_file_of_another_format_is_refused_in_one_rule(command, option, tmp_path, capsys, monkeypatch):
    # dispersion, plan --sweep-figure and weather name a figure file by its suffix, through one check
    from paratrooper.cli.main import main

    monkeypatch.chdir(tmp_path)
    argv = [command, "--vary", "deploy-time=uniform:58:62", "--samples", "2", option, "f.jpg"]
    if command == "weather":
        argv = [command, "no-such-file.nc", option, "f.jpg"]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err == f"paratrooper: error: {option}: must end in .png, .svg or .pdf, got 'f.jpg'", err
    assert not (tmp_path / "f.jpg").exists()


def test_figures_stopped_while_being_written_leave_none_behind(tmp_path):
    # a Ctrl-C among the files left five figures that no line announced
    import matplotlib.pyplot as plt

    from paratrooper.plotting.files import write_figures

    written = []

    def draw(i):
        fig, ax = plt.subplots()
        if i == 2:
            fig.savefig = lambda *a, **k: (_ for _ in ()).throw(KeyboardInterrupt())
        written.append(i)
        return {"ax": ax}

    folder = tmp_path / "figs"
    with pytest.raises(KeyboardInterrupt):
        write_figures({f"f{i}": (lambda i=i: draw(i)) for i in range(4)}, folder)
    plt.close("all")
    assert not folder.exists()


@pytest.mark.parametrize(
    ("changes", "line"),
    [
        # matplotlib's "dpi must be positive", and at 10**6 a MemoryError from the renderer
        ({"dpi": 0}, "dpi: must be a whole number from 10 to 2400, got 0"),
        ({"dpi": 10**6}, "dpi: must be a whole number from 10 to 2400, got 1000000"),
        ({"dpi": float("nan")}, "dpi: must be a whole number from 10 to 2400, got nan"),
        ({"folder": None}, "folder: must be a folder's name (a str or a path), got NoneType"),
    ],
)
def test_save_figures_refuses_a_resolution_or_folder_it_cannot_write(result, tmp_path, changes, line):
    given = {"folder": tmp_path / "figs", **changes}
    with pytest.raises(ParameterError) as refused:
        save_figures(result, **given)
    assert str(refused.value) == line
    assert list(tmp_path.iterdir()) == []


def test_save_figures_does_not_make_a_missing_parent(result, tmp_path, monkeypatch):
    # a parent removed during a run was made again, without a word
    from paratrooper.errors import OutputError

    monkeypatch.chdir(tmp_path)
    with pytest.raises(OutputError) as refused:
        save_figures(result, "gone/figs")
    assert str(refused.value) == "folder: cannot make 'gone/figs': its folder 'gone' does not exist"
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    ("call", "line"),
    [
        # AttributeErrors from inside: 'DispersionResult' object has no attribute 'x', 'str' object has no 'plot'
        (lambda r: plot_trajectory(None), "result must be a JumpResult, got None"),
        (lambda r: plot_velocity(r, ax="x"), "ax must be a matplotlib Axes or None, got 'x'"),
        (
            lambda r: __import__("paratrooper.plotting", fromlist=["x"]).plot_footprint(r),
            "result must be a DispersionResult, got JumpResult",
        ),
    ],
)
def test_a_plot_of_what_it_does_not_draw_is_refused_by_name(result, call, line):
    with pytest.raises(TypeError) as refused:
        call(result)
    assert str(refused.value) == line


def test_histograms_need_two_axes():
    from paratrooper.planning.dispersion import DispersionResult
    from paratrooper.plotting import plot_histograms

    empty = DispersionResult(REPORT_JUMP, {}, None, {}, __import__("numpy").array([]), {}, {})
    figure, ax = plt.subplots()
    with pytest.raises(TypeError, match=r"^axes must be two matplotlib Axes \(landing speed, opening peak\) or None"):
        plot_histograms(empty, axes=[ax])
    plt.close(figure)


def test_histograms_refuse_axes_that_are_no_sequence_naming_them():
    # measured before: "TypeError: object of type 'int' has no len()", naming nothing
    from paratrooper.planning.dispersion import DispersionResult
    from paratrooper.plotting import plot_histograms

    empty = DispersionResult(REPORT_JUMP, {}, None, {}, __import__("numpy").array([]), {}, {})
    with pytest.raises(TypeError, match=r"^axes must be two matplotlib Axes \(landing speed, opening peak\) or None"):
        plot_histograms(empty, axes=3)


def test_save_figures_into_a_refused_folder_leaves_no_figure_for_pyplot(result, tmp_path):
    # the four figures drawn before the refusal stayed open, and a notebook showed them all
    from paratrooper.errors import OutputError

    before = plt.get_fignums()
    with pytest.raises((OutputError, ParameterError)):
        save_figures(result, tmp_path / "gone" / "figs")
    assert plt.get_fignums() == before


def test_save_figures_refuses_an_empty_folder_name(result):
    with pytest.raises(ParameterError, match="^folder: must be a folder's name, got ''"):
        save_figures(result, "")


def test_a_polar_axes_for_a_pair_of_panels_is_refused_before_any_is_drawn():
    # measured before: plot_histograms drew its first panel, then matplotlib's "This method only works with the
    # ScalarFormatter" on the polar one
    import math

    from matplotlib.figure import Figure

    from paratrooper import REPORT_JUMP, run_dispersion
    from paratrooper.planning.uncertainty import Normal
    from paratrooper.plotting import plot_histograms

    d = run_dispersion(REPORT_JUMP.with_(duration=math.inf), {"mass": Normal(80.0, 5.0)}, 2, 1, fidelity="fast")
    fig = Figure()
    flat, polar = fig.add_subplot(211), fig.add_subplot(212, projection="polar")
    with pytest.raises(ParameterError, match=r"^axes: must be two 2D Axes \(rectilinear\), got a 'polar' one$"):
        plot_histograms(d, axes=[flat, polar])
    assert len(flat.patches) == 0
