"""The fit's air density is the package's ISA, against an independent implementation of the ICAO standard atmosphere."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from paratrooper.physics.atmosphere import ISA_EARTH_RADIUS, geopotential_height, isa_layer


def test_the_fits_layer_law_is_the_standard_atmosphere():
    """The law the fit declares below 11 km against the ambiance package's ICAO atmosphere (3e-7 measured)."""
    from ambiance import Atmosphere

    altitude = np.linspace(-5000.0, 11000.0 * ISA_EARTH_RADIUS / (ISA_EARTH_RADIUS - 11000.0), 401)
    layer = isa_layer(0.0)
    assert_allclose(layer.density_at(geopotential_height(altitude)), Atmosphere(altitude).density, rtol=5e-7)


def test_tropopause_is_11_km_geopotential():
    """The lowest layer, which the fit of a free fall below 11 km uses throughout, ends at 11 000 m geopotential (ICAO Doc 7488/3)."""
    assert isa_layer(0.0).top == pytest.approx(11000.0, abs=1e-9)
    tropopause = ISA_EARTH_RADIUS * 11000.0 / (ISA_EARTH_RADIUS - 11000.0)
    assert isa_layer(tropopause - 1.0) is isa_layer(-5000.0)
