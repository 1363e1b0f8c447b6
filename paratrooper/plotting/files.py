"""The figures' files: their formats, their names, and how a set of them is written to a folder.

Light on purpose: the command line checks the files it will write by these
names before a solve, and loads matplotlib only to draw them.
"""

from __future__ import annotations

import contextlib
import functools
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

from paratrooper.errors import ParameterError

#: The formats a figure is written in.
FORMATS = ("png", "svg", "pdf")
#: The resolution of a raster figure the package writes [dots per inch].
DPI = 120
#: The file stems of the report's figures, written for every result, in order.
REPORT_STEMS = ("trajectory", "position", "velocity")
#: The file stem of the opening's figure, written when the canopy opened in a phase of its own.
OPENING_STEM = "opening"
#: The file stems of the drift figures, written when the jump has wind or cross-range motion.
WIND_STEMS = ("ground_track", "trajectory_3d", "drift")
#: Every file stem a jump's figures may have.
JUMP_STEMS = (*REPORT_STEMS, OPENING_STEM, *WIND_STEMS)


def check_format(fmt: str) -> str:
    """`fmt` if it is one of :data:`FORMATS`, else a :class:`~paratrooper.errors.ParameterError` naming ``fmt``."""
    if fmt not in FORMATS:
        raise ParameterError("fmt", f"must be one of {', '.join(FORMATS)}, got {fmt!r}")
    return fmt


def figure_format(option: str, path: Path) -> str:
    """The format of the figure file `path` by its suffix, one of :data:`FORMATS`.

    Raises
    ------
    ParameterError
        Naming `option`, for another suffix.
    """
    from paratrooper.io.files import check_suffix

    return check_suffix(option, path, FORMATS)


def check_dpi(dpi: Any) -> int:
    """`dpi` if it is a resolution a figure can be written at (:data:`~paratrooper.validation.LIMITS`), else a ParameterError."""
    from paratrooper.validation import check_whole

    return check_whole("dpi", dpi)


def write_figure(figure: Any, target: Any, fmt: str, dpi: int = DPI) -> None:
    """Write one matplotlib `figure` in `fmt` to `target` (a path or a checked output target), whole or not at all."""
    from paratrooper.io.files import write_output

    check_dpi(dpi)
    write_output(target, functools.partial(figure.savefig, format=fmt, dpi=dpi), binary=True)


def write_figures(
    draws: Mapping[str, Callable[[], Any]],
    folder: str | Path,
    fmt: str = "png",
    dpi: int = DPI,
    option: str = "folder",
    inputs: Mapping[str, str | Path | None] | None = None,
) -> list[Path]:
    """Draw each figure of `draws` and write it to ``folder/STEM.FMT``; return the paths, in order.

    Parameters
    ----------
    draws : mapping of str to callable
        Each file stem and a function of no argument that draws the figure
        and returns what a plot function of the package returns (a dict
        whose ``"ax"`` is the figure's Axes).
    folder : str or Path
        Made if missing, in its parent, which must exist.
    fmt : str
        One of :data:`FORMATS`.
    dpi : int
        Resolution of a raster format [dots per inch].
    option : str
        What a refused folder or write is blamed on (the command line's ``--figures``).
    inputs : mapping of str to path, optional
        Files no figure may be written over, by what they are (a jump's own
        wind table: :func:`paratrooper.scenario.jump.jump_inputs`), checked
        for every figure before any is written.

    Notes
    -----
    Every figure is drawn before the folder is made and the first file is
    written, so that a figure that cannot be drawn leaves nothing behind; each
    file appears whole or not at all (:func:`paratrooper.io.files.write_output`).
    """
    from paratrooper.io.files import check_name

    check_format(fmt)
    check_dpi(dpi)
    check_name(option, folder, "a folder's name")
    drawn: dict[str, Any] = {}
    try:
        if inputs and Path(folder).is_dir():
            from paratrooper.io.files import check_outputs

            # before any is drawn: a sounding named trajectory.png in the folder was replaced by the figure
            for stem in draws:
                check_outputs({option: Path(folder) / f"{stem}.{fmt}"}, inputs)
        for stem, draw in draws.items():
            drawn[stem] = draw()["ax"].figure
        return _written(drawn, folder, fmt, dpi, option)
    finally:
        from paratrooper.plotting.axes import forget

        for figure in drawn.values():  # written or refused, not to be shown (a notebook shows pyplot's figures)
            forget(figure)


def _written(drawn: dict[str, Any], folder: str | Path, fmt: str, dpi: int, option: str) -> list[Path]:
    """Write the figures `drawn` into `folder` (made if missing), all or none (:func:`write_figures`)."""
    from paratrooper.io.files import make_folder, write_output

    new = not Path(folder).exists()
    folder = make_folder(folder, option)
    paths: list[Path] = []
    try:
        for stem, figure in drawn.items():
            path = folder / f"{stem}.{fmt}"
            write_output(path, functools.partial(figure.savefig, format=fmt, dpi=dpi), binary=True, option=option)
            paths.append(path)
    except BaseException:
        # stopped (a Ctrl-C) or failed among the files: the figures written are none of a set the caller
        # announces, so they go, and the folder with them if this call made it
        for path in paths:
            path.unlink(missing_ok=True)
        if new:
            with contextlib.suppress(OSError):
                folder.rmdir()
        raise
    return paths
