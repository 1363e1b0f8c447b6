"""A solve whose run folder's results are removed while it runs fails in one line, and prints nothing.

A temporary-folder cleaner that empties the folder under a running solve
left GEKKO's ``load_results`` to print "Error: 'results.json' not found" on
the caller's standard output and keep its last values, which a jump's
assembly then failed on as an internal error (numpy's concatenation of
arrays of other lengths).
"""

from __future__ import annotations

import os

import pytest

from paratrooper.errors import SolveError
from paratrooper.gekko import session as session_module
from paratrooper.gekko.session import GekkoSession
from paratrooper.gekko.settings import GekkoOptions


def test_results_removed_during_the_solve_are_a_solve_error_and_nothing_on_stdout(monkeypatch, capsys, gekko_tmp):
    read = session_module._output

    def then_removed(process, max_time):
        out = read(process, max_time)
        os.remove(os.path.join(s.folder, "results.json"))
        return out

    monkeypatch.setattr(session_module, "_output", then_removed)
    with GekkoSession(GekkoOptions(imode=3, nodes=2, tolerance=1e-6, max_time=60.0, max_iter=100), label="t") as s:
        x = s.gekko.Var(value=1.0)
        s.gekko.Equation(x**2 == 4.0)
        with pytest.raises(SolveError, match=r"^t: GEKKO solve failed: its run folder's results were removed"):
            s.solve()
    assert capsys.readouterr().out == ""
    assert not os.path.exists(s.folder)
