"""The ICAO standard atmosphere against the published table, and the spline table."""

import math
from decimal import Decimal

import numpy as np
import pytest

from paratrooper import ParameterError
from paratrooper.physics.atmosphere import (
    ATMOSPHERES,
    ISA_HIGH,
    ISA_LOW,
    ConstantAtmosphere,
    StandardAtmosphere,
    density_table,
    isa_density,
)

# ICAO Doc 7488/3 (1993), Manual of the ICAO Standard Atmosphere, density at
# geometric altitude [m] -> [kg/m³], to the digits written here.
ICAO_TABLE = {
    0.0: "1.225",
    1000.0: "1.11166",
    2000.0: "1.00655",
    5000.0: "0.73643",
    11000.0: "0.364801",
}


def half_unit_in_last_digit(printed: str) -> float:
    """The rounding error bound of a printed value: the true value lies within this."""
    return 0.5 * 10.0 ** Decimal(printed).as_tuple().exponent


def test_atmospheres():
    assert ATMOSPHERES == ("constant", "isa")


@pytest.mark.parametrize(("altitude", "printed"), ICAO_TABLE.items())
def test_isa_density_matches_the_icao_table(altitude, printed):
    # A printed value is the exact one rounded to its last digit, so the exact
    # one lies within half a unit of that digit (5e-4 for 1.225, i.e. 4e-4
    # relative; 5e-6 to 5e-7 absolute for the others, i.e. 1.4e-6 to 7e-6
    # relative). ambiance evaluates the same formulas in double precision, so
    # any larger difference would be a real error (e.g. geopotential instead of
    # geometric height: 0.36392 instead of 0.364801 at 11 km).
    rho = isa_density(altitude)
    assert isinstance(rho, float)
    assert rho == pytest.approx(float(printed), rel=0, abs=half_unit_in_last_digit(printed))


def test_sea_level_density_follows_from_the_defining_constants():
    # ρ0 = p0/(R·T0) with p0 = 101325 Pa, R = 287.05287 J/(kg·K), T0 = 288.15 K.
    assert isa_density(0.0) == pytest.approx(101325.0 / (287.05287 * 288.15), rel=1e-7)


def test_isa_density_takes_arrays_and_keeps_their_shape():
    altitudes = np.array([[0.0, 1000.0], [2000.0, 5000.0]])
    rho = isa_density(altitudes)
    assert isinstance(rho, np.ndarray)
    assert rho.shape == (2, 2)
    expected = [[isa_density(h) for h in row] for row in altitudes]
    np.testing.assert_allclose(rho, expected, rtol=1e-15)
    np.testing.assert_allclose(isa_density([0, 11000]), [1.225, 0.364801], rtol=1e-5)
    assert isa_density(np.array([])).shape == (0,)


def test_isa_density_accepts_the_ends_of_the_table():
    assert isa_density(ISA_LOW) > isa_density(0.0) > isa_density(ISA_HIGH) > 0.0


@pytest.mark.parametrize(
    "bad", [ISA_LOW - 1.0, ISA_HIGH + 1.0, -1e6, [0.0, 9e4], math.nan, math.inf, [0.0, math.nan], "100", None, True]
)
def test_isa_density_rejects_bad_altitudes(bad):
    with pytest.raises(
        ParameterError, match=r"^altitude: must be a finite number or array of numbers from -5004 to 81020 \[m\]"
    ):
        isa_density(bad)


def test_isa_density_needs_no_ambiance(monkeypatch):
    import sys

    # ambiance is the tests' independent reference, not a dependency of the package
    monkeypatch.setitem(sys.modules, "ambiance", None)  # makes `import ambiance` fail
    assert isa_density(0.0) == pytest.approx(1.225, abs=5e-4)


def test_density_table_covers_the_range_with_both_ends():
    altitudes, densities = density_table(0.0, 5000.0)
    assert altitudes.shape == densities.shape == (101,)
    assert altitudes[0] == 0.0
    assert altitudes[-1] == 5000.0
    np.testing.assert_allclose(np.diff(altitudes), 50.0, rtol=1e-12)
    np.testing.assert_array_less(np.diff(densities), 0.0)  # falling all the way up
    np.testing.assert_allclose(densities, isa_density(altitudes), rtol=1e-15)
    assert densities[0] == pytest.approx(1.225, abs=5e-4)
    assert densities[-1] == pytest.approx(0.73643, abs=5e-6)


def test_density_table_spacing_that_does_not_divide_the_range():
    altitudes, densities = density_table(-10.0, 1000.0, spacing=300.0)
    assert altitudes[0] == -10.0
    assert altitudes[-1] == 1000.0
    assert len(altitudes) == 5  # ceil(1010/300) = 4 intervals
    spacing = np.diff(altitudes)
    np.testing.assert_allclose(spacing, 1010.0 / 4, rtol=1e-12)  # even, and so under 300 m
    np.testing.assert_array_less(np.diff(densities), 0.0)  # falling all the way up


def test_density_table_short_range_has_two_points():
    altitudes, _ = density_table(100.0, 120.0)
    np.testing.assert_array_equal(altitudes, [100.0, 120.0])


@pytest.mark.parametrize(
    ("args", "match"),
    [
        ((ISA_LOW - 1.0, 1000.0), r"^low: must be a finite number >= -5004 and <= 81020 \[m\]"),
        ((0.0, ISA_HIGH + 1.0), r"^high: must be a finite number >= -5004 and <= 81020 \[m\]"),
        ((math.nan, 1000.0), r"^low: "),
        (("0", 1000.0), r"^low: "),
        ((1000.0, 1000.0), r"^high: must be more than low = 1000 m, got 1000 m$"),
        ((1000.0, 0.0), r"^high: must be more than low"),
        ((0.0, 1000.0, 0.0), r"^spacing: must be a finite number > 0 \[m\]"),
        ((0.0, 1000.0, -5.0), r"^spacing: "),
        ((0.0, 1000.0, math.inf), r"^spacing: "),
    ],
)
def test_density_table_rejects_bad_input(args, match):
    with pytest.raises(ParameterError, match=match):
        density_table(*args)


# --- the atmosphere objects -------------------------------------------------------------


def test_constant_atmosphere_is_its_density_everywhere():
    from paratrooper.physics.atmosphere import ConstantAtmosphere

    air = ConstantAtmosphere(1.1)
    assert air.density(3000.0) == 1.1
    np.testing.assert_array_equal(air.density(np.array([0.0, 9000.0])), [1.1, 1.1])
    assert air.declare(None, None) == 1.1  # a number on the model: no variable, no equation
    assert air.kind == "constant"


@pytest.mark.parametrize("bad", [0.0, -1.0, math.nan, "1.2", True])
def test_constant_atmosphere_rejects_bad_densities(bad):
    from paratrooper.physics.atmosphere import ConstantAtmosphere

    with pytest.raises(ParameterError, match=r"^air_density: must be a finite number >= 0.001 and <= 2 \[kg/m³\]"):
        ConstantAtmosphere(bad)


@pytest.mark.parametrize(("altitude", "printed"), ICAO_TABLE.items())
def test_standard_atmosphere_matches_the_icao_table(altitude, printed):
    from paratrooper.physics.atmosphere import StandardAtmosphere

    assert StandardAtmosphere().density(altitude) == pytest.approx(
        float(printed), rel=0, abs=half_unit_in_last_digit(printed)
    )


def test_the_declared_standard_atmosphere_follows_ambiance_between_its_knots():
    # The density a GEKKO model sees (a cubic spline through 100-m knots) against
    # ambiance itself, at grid points between the knots: the spline's error for
    # the smooth ISA profile is of order h⁴ times the fourth derivative,
    # measured 1.7e-9 relative here.
    import shutil

    from ambiance import Atmosphere
    from gekko import GEKKO

    from paratrooper.physics.atmosphere import StandardAtmosphere

    m = GEKKO(remote=False)
    try:
        m.time = np.linspace(0.0, 100.0, 41)
        y = m.Var(value=4987.0)
        m.Equation(y.dt() == -47.3)  # a descent through 4730 m: altitudes that are not knots
        rho = StandardAtmosphere().declare(m, y, span=(-2000.0, 5500.0), guess=0.74)
        m.options.IMODE, m.options.NODES = 4, 3
        m.solve(disp=False)
        heights = 4987.0 - 47.3 * np.asarray(m.time)
        expected = Atmosphere(heights).density
        np.testing.assert_allclose(np.asarray(rho.value)[1:], expected[1:], rtol=1e-8)
    finally:
        shutil.rmtree(m._path, ignore_errors=True)


@pytest.mark.parametrize(
    ("atmosphere", "altitude"),
    [
        (StandardAtmosphere(), np.ma.array([0.0, 1.0], mask=[0, 1])),
        (StandardAtmosphere(), ["100"]),
        (ConstantAtmosphere(1.1), "x"),
        (ConstantAtmosphere(1.1), float("nan")),
        (ConstantAtmosphere(1.1), np.ma.array([0.0, 1.0], mask=[0, 1])),
    ],
    ids=["isa masked", "isa text", "constant text", "constant nan", "constant masked"],
)
def test_an_atmosphere_refuses_altitudes_that_are_not_numbers(atmosphere, altitude):
    # measured before: the masked altitude computed as if given, "100" read as 100 m, and the constant
    # atmosphere's density returned for "x" and NaN
    with pytest.raises(ParameterError, match="^altitude: must be a finite number or array of numbers"):
        atmosphere.density(altitude)
