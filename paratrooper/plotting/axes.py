"""The axes of a new figure, with the package's fixed margins."""

from __future__ import annotations

import functools
import inspect
import sys
from collections.abc import Callable
from typing import Any, TypeVar

from matplotlib.axes import Axes
from matplotlib.figure import Figure, FigureBase, SubplotParams

from paratrooper.errors import ParameterError
from paratrooper.validation import check_kind, kind_shown

#: Margins of the single-axes figures, as fractions of the figure: fixed rather
#: than a layout engine's, which draws each figure twice to measure its labels
#: (measured: 0.06 s of CPU per figure, a third of writing one). They fit the
#: tick labels, axis labels and title of these figures at 6.4 by 4.8 inches.
MARGINS = SubplotParams(left=0.13, right=0.96, bottom=0.1, top=0.93)
#: The same with room on the right for a secondary axis.
MARGINS_SECONDARY = SubplotParams(left=0.13, right=0.87, bottom=0.1, top=0.93)


def new_figure(**kwargs: Any) -> Figure:
    """A new figure (`kwargs` as :class:`~matplotlib.figure.Figure` takes them): pyplot's if the caller uses pyplot.

    In a notebook or a script that imported :mod:`matplotlib.pyplot`, the
    figure is pyplot's, so that the notebook shows it and ``plt.show()``
    does (a bare figure is shown by neither: ``plot_trajectory(result)``
    showed nothing). Otherwise (the command line, which writes its figures)
    it is a bare figure, and pyplot is never loaded nor given a figure to
    keep.
    """
    pyplot = sys.modules.get("matplotlib.pyplot")
    if pyplot is not None:
        return pyplot.figure(**kwargs)
    return Figure(**kwargs)


def forget(figure: Figure) -> None:
    """Take `figure` from pyplot, if pyplot holds it: a figure written to a file is not one to show."""
    pyplot = sys.modules.get("matplotlib.pyplot")
    if pyplot is not None:
        pyplot.close(figure)


def get_axes(ax: Axes | None, margins: SubplotParams | None = MARGINS) -> Axes:
    """`ax`, or the axes of a new figure (:func:`new_figure`) with `margins` (None: a constrained layout)."""
    if ax is not None:
        return ax
    if margins is None:
        return new_figure(figsize=(6.4, 4.8), layout="constrained").add_subplot()
    return new_figure(figsize=(6.4, 4.8), subplotpars=margins).add_subplot()


F = TypeVar("F", bound=Callable[..., Any])


def check_axes_pair(axes: Any, what: str) -> list[Axes]:
    """`axes` as a list of two 2D matplotlib Axes, else a TypeError (not two Axes) or a ParameterError (a polar one).

    `what` says what each draws (``"landing speed, opening peak"``). A polar
    Axes failed inside matplotlib after half the figure was drawn.
    """
    if isinstance(axes, Axes) or not hasattr(axes, "__len__") or len(axes) != 2:
        raise TypeError(f"axes must be two matplotlib Axes ({what}) or None, got {kind_shown(axes)}")
    for ax in axes:
        check_kind(ax, Axes, "axes", f"two matplotlib Axes ({what}) or None")
        if getattr(ax, "name", None) != "rectilinear":
            raise ParameterError("axes", f"must be two 2D Axes (rectilinear), got a {ax.name!r} one")
    return list(axes)


def draws(*kinds: type, three_d: bool = False) -> Callable[[F], F]:
    """A plot function's checks: its first argument one of `kinds`, and an ``ax`` given an Axes of its kind.

    Handed another result (a dispersion's to :func:`plot_trajectory`, None,
    a string), a plot failed deep inside with an AttributeError; it is a
    TypeError naming the argument. A 2D plot given any Axes but a
    rectilinear one (a 3D, a polar, a map projection's) or a 3D plot given
    a 2D one (`three_d`) is a ParameterError naming ``ax``, before anything
    is drawn: a polar Axes took the metres of x for radians, a 3D one failed
    inside matplotlib (``Axes3D.quiver()`` missing arguments).
    """
    wanted_axes = "3d" if three_d else "rectilinear"

    def decorate(function: F) -> F:
        signature = inspect.signature(function)
        first = next(iter(signature.parameters))
        wanted = " or ".join("None" if kind is type(None) else kind.__name__ for kind in kinds)
        # only a jump's result has a 3D plot to point to
        jump_plot = any(kind.__name__ == "JumpResult" for kind in kinds)

        @functools.wraps(function)
        def checked(*args: Any, **kwargs: Any) -> Any:
            bound = signature.bind(*args, **kwargs)
            value = bound.arguments.get(first)
            check_kind(value, kinds, first, f"a {wanted}")
            ax = check_kind(bound.arguments.get("ax"), (Axes, type(None)), "ax", "a matplotlib Axes or None")
            # a figure of panels takes its Figure (or SubFigure): an Axes there failed on fig.subplots
            fig = bound.arguments.get("fig")
            check_kind(fig, (FigureBase, type(None)), "fig", "a matplotlib Figure or None")
            # an Axes' name is its projection's: "rectilinear" for plain 2D axes, "3d", "polar", "aitoff", ...
            if ax is not None and getattr(ax, "name", None) != wanted_axes:
                raise ParameterError(
                    "ax",
                    f"must be a 3D Axes (add_subplot(projection='3d')), got a {ax.name!r} one"
                    if three_d
                    else f"must be a 2D Axes (rectilinear), got a {ax.name!r} one"
                    + (" (plot_trajectory_3d draws in 3D)" if ax.name == "3d" and jump_plot else ""),
                )
            return function(*args, **kwargs)

        return checked  # type: ignore[return-value]

    return decorate
