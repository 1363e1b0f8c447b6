"""Warm starts: the solution of a like model as the initial guess of a solve.

A dispersion solves hundreds of models that differ only in their numbers (a
wind, a pull altitude): the same variables and equations on the same number
of grid points. IPOPT converges in fewer iterations from a neighbour's
solution than from GEKKO's flat initial guess. APMonitor keeps a solution as
restart files in the run folder (``sim.t0``, ``sim.dxdt``: every collocation
node); :class:`WarmStarts` keeps their text and the solved values in memory,
so that every run folder is still removed after its solve, and writes them
into the folder of a like model before that one is solved.

The guesses come from one nominal jump, solved once (its solves recorded by
:meth:`WarmStarts.capture`), never from whichever sample ran last, so each
sample's answer depends on its own inputs and the nominal jump only: the
same with any number of workers.

A sample's grid may have a point more or fewer than the nominal's (its pull
crosses one more row of a wind table, its inflation starts a row lower);
it then starts from the nominal's solution laid onto its own grid
(:meth:`_Guess.on_grid`): each of its elements takes the nodes of the
nominal's element at the same fraction of the phase, and each grid point
the nominal's values there, linearly interpolated. Without it such a solve
started from GEKKO's flat guess, about 10 IPOPT iterations instead of 3 to
5 (:doc:`/benchmarks`).
"""

from __future__ import annotations

import os
import re
import threading
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from paratrooper.gekko.session import folder, model_text, variables

#: APMonitor's restart files of a simulation: the values and the slopes at every node.
RESTART_FILES = ("sim.t0", "sim.dxdt")
#: A number with its sign, if any (GEKKO writes ``y-2.0`` or ``y+2.0``, never ``y+-2.0``), not inside a name.
_NUMBER = re.compile(r"[-+]?(?<![\w.])(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
#: A GEKKO name (``v3``, ``i12``, ``p1``): GEKKO numbers some of them on a count kept across models.
_NAME = re.compile(r"\b([a-z]+)(\d+)\b")
#: A declaration's initial value (``v1 = 5000``): a number before a solve, absent after it.
_DECLARED = re.compile(r"^(\s*[a-z]+\d+)\s*=\s*[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?\s*$", re.MULTILINE)


#: A node's name in a restart file's line: ``p(<element>).n(<node>).``.
_NODE = re.compile(r"p\((\d+)\)\.n\((\d+)\)\.")


def _fractions(time: np.ndarray) -> np.ndarray:
    """The grid's times as fractions of the phase, 0 to 1 (a free end's grid is that already)."""
    return (time - time[0]) / (time[-1] - time[0])


@dataclass
class _Restart:
    """A restart file cut into its nodes: its first line, and each node's lines with the node's name blanked."""

    header: str
    nodes: dict[tuple[int, int], str]

    @classmethod
    def parse(cls, text: str) -> _Restart:
        header, _, body = text.partition("\n")
        nodes: dict[tuple[int, int], list[str]] = {}
        for line in body.splitlines(keepends=True):
            found = _NODE.search(line)
            if found is None:  # a blank line at the end
                continue
            node = (int(found.group(1)), int(found.group(2)))
            nodes.setdefault(node, []).append(line[: found.start()] + "\0" + line[found.end() :])
        return cls(header + "\n", {node: "".join(lines) for node, lines in nodes.items()})

    def on(self, elements: np.ndarray) -> str:
        """The file for a grid whose element ``j`` (from 1) takes this file's element ``elements[j - 1]``.

        APMonitor reads which values are free from the file (a ``*`` after
        the name): the phase's first node (its start, fixed but for a free
        end's duration) and its last (an end altitude fixed) are the file's
        own first and last, and no other node takes the last one's marks.
        """
        final, last = max(self.nodes)
        parts = [self.header]
        for j, i in enumerate(elements.tolist(), start=1):
            # the first element has the phase's start as its first node; the others share it with the one before
            for k in range(1 if j == 1 else 2, last + 1):
                if k == 1:
                    node = (1, 1)
                elif j == elements.size and k == last:
                    node = (final, last)
                else:
                    node = (i, last - 1) if (i, k) == (final, last) else (i, k)
                parts.append(self.nodes[node].replace("\0", f"p({j}).n({k})."))
        return "".join(parts)


@dataclass
class _Guess:
    files: dict[str, str]
    values: list[np.ndarray]
    time: np.ndarray
    restarts: dict[str, _Restart] = field(default_factory=dict)

    def on_grid(self, time: np.ndarray) -> _Guess:
        """This solution laid onto a grid of another number of points (`time` [s], or fractions of a free end's).

        Element ``j`` of the new grid takes the nodes of the element of this
        one that holds its middle, both grids counted as fractions of the
        phase; the values at the grid points are interpolated linearly.
        """
        old, new = _fractions(self.time), _fractions(time)
        middles = 0.5 * (new[1:] + new[:-1])
        elements = np.clip(np.searchsorted(old, middles), 1, old.size - 1)
        if not self.restarts:
            self.restarts = {name: _Restart.parse(text) for name, text in self.files.items()}
        files = {name: restart.on(elements) for name, restart in self.restarts.items()}
        values = [np.interp(new, old, v) if v.size == old.size else v for v in self.values]
        return _Guess(files, values, time)


@dataclass
class WarmStarts:
    """Solutions by model structure, recorded from one jump, offered to like models.

    While :attr:`recording`, :meth:`capture` keeps the first solution of each
    structure; afterwards :meth:`apply` writes the matching one into a model
    about to be solved. A structure is the model's text with its numbers
    blanked and its names numbered in the order they appear, and its number
    of grid points and nodes.
    """

    recording: bool = True
    _guesses: dict[str, dict[int, _Guess]] = field(default_factory=dict)
    _lock: threading.Lock = field(default_factory=threading.Lock, repr=False)

    @staticmethod
    def key(m: Any) -> str:
        """The structure of GEKKO model `m`: its model text without numbers, and its collocation nodes."""
        text = _DECLARED.sub(r"\1", model_text(m))
        names: dict[str, str] = {}
        # names in the order they first appear, so that two like models read the same
        text = _NAME.sub(lambda found: names.setdefault(found.group(0), f"{found.group(1)}_{len(names)}"), text)
        return f"{_NUMBER.sub('#', text)}|{m.options.NODES}"

    def __len__(self) -> int:
        return sum(len(grids) for grids in self._guesses.values())

    def apply(self, m: Any) -> bool:
        """Give model `m` (not solved yet) the recorded solution of its structure as its guess; True if there was one.

        The solution recorded on a grid of as many points is taken as it is;
        otherwise the one on the nearest number of points (the fewer on a
        tie), laid onto `m`'s grid. The initial values of `m`'s variables are
        kept: they are the state it starts from.
        """
        if self.recording:
            return False
        grids = self._guesses.get(self.key(m))
        if not grids:
            return False
        time = np.asarray(m.time, dtype=float)
        guess = grids.get(time.size)
        if guess is None:
            nearest = min(grids, key=lambda n: (abs(n - time.size), n))
            with self._lock:  # the restart files are cut into nodes once, by the first thread that needs them
                guess = grids[nearest].on_grid(time)
        for variable, values in zip(variables(m), guess.values, strict=True):
            start = np.atleast_1d(np.asarray(variable.value.value, dtype=float))[0]
            variable.value = np.concatenate([[start], values[1:]])
        for name, text in guess.files.items():
            with open(os.path.join(folder(m), name), "w", encoding="utf-8") as file:
                file.write(text)
        m.options.TIME_SHIFT = 0  # read the restart files as they are, not shifted by a step
        return True

    def capture(self, m: Any) -> None:
        """Keep the solution of solved model `m` if recording and its structure on its number of points is new."""
        if not self.recording:
            return
        key = self.key(m)
        files = {}
        for name in RESTART_FILES:
            path = os.path.join(folder(m), name)
            if not os.path.exists(path):
                return
            with open(path, encoding="utf-8") as file:
                files[name] = file.read()
        values = [np.atleast_1d(np.asarray(v.value.value, dtype=float)).copy() for v in variables(m)]
        time = np.asarray(m.time, dtype=float).copy()
        with self._lock:
            self._guesses.setdefault(key, {}).setdefault(time.size, _Guess(files, values, time))

    def freeze(self) -> WarmStarts:
        """Stop recording; the solutions kept are then offered by :meth:`apply`."""
        self.recording = False
        return self
