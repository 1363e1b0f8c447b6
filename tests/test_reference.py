"""The tests' own ICAO density (tests/reference.py) is the ``ambiance`` package's, so that a comparison with
the independent integrator is a comparison with ambiance's standard atmosphere."""

from __future__ import annotations

import numpy as np
import pytest

from tests.reference import icao_density


def test_the_references_icao_density_is_ambiances_over_its_whole_range():
    ambiance = pytest.importorskip("ambiance")
    # ambiance's range, every layer's base and points either side of each (geometric metres)
    bases = np.array([0.0, 11000.0, 20000.0, 32000.0, 47000.0, 51000.0, 71000.0, 80000.0])
    geometric = bases * 6356766.0 / (6356766.0 - bases)
    altitudes = np.concatenate([np.linspace(-5004.0, 81020.0, 8001), geometric, geometric - 0.01, geometric + 0.01])
    expected = ambiance.Atmosphere(altitudes).density
    got = np.array([icao_density(float(h)) for h in altitudes])
    # the same formulas and table in double precision: measured 7.8e-15 apart at most
    np.testing.assert_allclose(got, expected, rtol=1e-13, atol=0.0)
