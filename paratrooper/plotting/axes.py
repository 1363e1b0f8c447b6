"""The axes of a new figure, with the package's fixed margins."""

from __future__ import annotations

import sys
from typing import Any

from matplotlib.axes import Axes
from matplotlib.figure import Figure, SubplotParams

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
