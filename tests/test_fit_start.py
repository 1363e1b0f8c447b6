"""A fit of the first seconds of a free fall, short of the terminal speed, converges on the truth.

The start guess of the drag takes the fastest fall of the fitted fixes as
the terminal speed: early in a fall it is well short of it, the guess too
large, and IPOPT's first steps took the altitude above the span of the
density (where the standard atmosphere's power law has a negative base).
"""

from __future__ import annotations

import pytest

from paratrooper.logs.fit import fit_freefall, segment
from paratrooper.logs.phases import find_phases
from paratrooper.logs.tracks import read_track
from tests.synthetic_tracks import synthetic_log


# the synthetic log takes 10 s to make: one case by default
@pytest.mark.parametrize("kept", [10.5, pytest.param(12.0, marks=pytest.mark.slow)])
def test_the_first_seconds_of_a_free_fall_fit_the_true_drag(tmp_path, kept):
    # measured before: "the solver found no solution (it did not converge)" for 10.5 and 12 s of 44
    s = synthetic_log(seed=3, version=2)
    path = tmp_path / "TRACK.CSV"
    path.write_text(s.text, encoding="utf-8")
    track = read_track(path)
    phases = find_phases(track)
    t0, t1 = segment(phases.exit.t, phases.deploy.t)
    fit = fit_freefall(track, t0, t1, holdout=t1 - t0 - kept, band_height=None, varying=False)
    drag = fit.drag_area_per_mass
    assert drag.stderr is not None
    assert abs(drag.value - s.drag_area_per_mass) <= 3.0 * drag.stderr
