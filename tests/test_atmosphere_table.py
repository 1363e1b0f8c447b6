"""The tabulated atmosphere against scipy: a hydrostatic profile integrated here from its own temperatures."""

import math
import shutil

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.interpolate import interp1d

from paratrooper import ParameterError
from paratrooper.physics.atmosphere import TabulatedAtmosphere, read_atmosphere_table

# The test's own constants (ICAO Doc 7488/3): g0, R of dry air, the Earth radius of the geopotential.
G0, R, R0 = 9.80665, 287.05287, 6356766.0
LAPSE = -0.0065  # K/m, in geopotential height
# A temperature profile with an inversion: (geometric altitude [m], temperature [K]), linear between.
LEVELS = np.array([150.0, 400.0, 700.0, 1100.0, 1600.0, 2300.0, 3100.0, 4200.0, 5600.0])
TEMPS = np.array([291.0, 290.2, 292.0, 289.0, 285.5, 281.0, 276.3, 269.0, 259.5])
P0 = 99500.0  # Pa at the lowest level


def temperature(z):
    return float(np.interp(z, LEVELS, TEMPS))


def hydrostatic(z_end, p_start=P0, z_start=LEVELS[0], temp=temperature):
    """scipy's pressure at z_end from dp/dz = −p·g(z)/(R·T(z)), g = g0·(r0/(r0 + z))²."""

    def rhs(z, p):
        return [-p[0] * G0 * (R0 / (R0 + z)) ** 2 / (R * temp(z))]

    return solve_ivp(rhs, (z_start, z_end), [p_start], method="DOP853", rtol=1e-12, atol=1e-9).y[0, -1]


@pytest.fixture(scope="module")
def table():
    pressures = [hydrostatic(z) if z > LEVELS[0] else P0 for z in LEVELS]
    densities = [p / (R * t) for p, t in zip(pressures, TEMPS, strict=True)]
    return TabulatedAtmosphere(tuple(LEVELS), tuple(TEMPS), tuple(pressures), tuple(densities), source="test")


# The corners are smooth over δ = 1e-4 m: at a row the value moves by at most δ/2 times the change of
# slope there, below 5e-5 m · 0.02 K/m = 1e-6 K for the temperature, 5e-5 m · 1e-4 /m = 5e-9 for ln ρ.
CORNER_T, CORNER_LOG = 1e-6, 5e-9


def test_the_rows_are_the_tables_own_numbers(table):
    for h, t, p, rho in zip(table.altitudes, table.temperatures, table.pressures, table.densities, strict=True):
        assert table.density(h) == pytest.approx(rho, rel=CORNER_LOG)
        assert table.temperature(h) == pytest.approx(t, rel=0, abs=CORNER_T)
        assert table.pressure(h) == pytest.approx(p, rel=CORNER_LOG)


def test_between_the_rows_density_is_log_linear_as_scipy_interpolates_it(table):
    # scipy's own linear interpolation of ln ρ and of T: the table's smoothed corners are 1e-4 m wide
    y = np.linspace(LEVELS[0], LEVELS[-1], 997)
    log_rho = interp1d(np.asarray(table.altitudes), np.log(table.densities))(y)
    np.testing.assert_allclose(table.density(y), np.exp(log_rho), rtol=CORNER_LOG)
    np.testing.assert_allclose(table.temperature(y), interp1d(LEVELS, TEMPS)(y), rtol=0, atol=CORNER_T)


def test_one_altitude_as_a_float_is_the_same_interpolation_beside_every_row(table):
    # an integrator asks for one float at a time (its own path in the code): the same scipy line,
    # in the middle of each layer and a micrometre, a millimetre and half a metre from each row
    offsets = (-0.5, -1e-3, -1e-6, 0.0, 1e-6, 1e-3, 0.5)
    y = [float(h + d) for h in LEVELS for d in offsets if LEVELS[0] <= h + d <= LEVELS[-1]]
    y += [float(v) for v in 0.5 * (LEVELS[:-1] + LEVELS[1:])]
    log_rho = interp1d(np.asarray(table.altitudes), np.log(table.densities))(y)
    log_p = interp1d(np.asarray(table.altitudes), np.log(table.pressures))(y)
    for z, expected_rho, expected_p in zip(y, np.exp(log_rho), np.exp(log_p), strict=True):
        assert isinstance(table.density(z), float)
        assert table.density(z) == pytest.approx(expected_rho, rel=CORNER_LOG)
        assert table.pressure(z) == pytest.approx(expected_p, rel=CORNER_LOG)
        assert table.temperature(z) == pytest.approx(temperature(z), rel=0, abs=CORNER_T)


def test_between_the_rows_density_is_the_hydrostatic_profile_within_its_chord_error(table):
    # ln ρ's chord is off the exact profile by at most max|(ln ρ)''|·Δh²/8 on each layer; the exact
    # profile is scipy's hydrostatic pressure over R·T. The bound comes from the layer's own numbers.
    for i in range(LEVELS.size - 1):
        z = np.linspace(LEVELS[i], LEVELS[i + 1], 9)[1:-1]
        exact = np.array([hydrostatic(zi) / (R * temperature(zi)) for zi in z])
        dh, beta, t = LEVELS[i + 1] - LEVELS[i], (TEMPS[i + 1] - TEMPS[i]) / (LEVELS[i + 1] - LEVELS[i]), TEMPS[i]
        curvature = abs((G0 / (R * min(TEMPS[i : i + 2])) + beta / min(TEMPS[i : i + 2])) * beta) / min(
            TEMPS[i : i + 2]
        ) + 2 * G0 / R0 / (R * min(TEMPS[i : i + 2]))  # the gravity's fall with height curves ln ρ too
        bound = curvature * dh**2 / 8.0
        assert np.max(np.abs(np.log(table.density(z) / exact))) <= bound * 1.01 + 1e-10, (i, t)


def test_above_the_table_the_temperature_lapses_and_the_pressure_is_hydrostatic(table):
    top, t_top, p_top = LEVELS[-1], TEMPS[-1], table.pressures[-1]

    def lapsing(z):  # T_e + β·(H − H_e), H = r0·z/(r0 + z)
        return t_top + LAPSE * (R0 * z / (R0 + z) - R0 * top / (R0 + top))

    for z in (6000.0, 7500.0, 9000.0):
        p = hydrostatic(z, p_top, top, lapsing)
        assert table.temperature(z) == pytest.approx(lapsing(z), rel=1e-10)
        assert table.pressure(z) == pytest.approx(p, rel=1e-9)
        # the density continues from the row's own density (which may hold humidity) on the same law
        assert table.density(z) == pytest.approx(table.densities[-1] * (p / p_top) * (t_top / lapsing(z)), rel=1e-9)


def test_below_the_table_the_same_continuation_down_to_the_ground(table):
    bottom, t0 = LEVELS[0], TEMPS[0]

    def lapsing(z):
        return t0 + LAPSE * (R0 * z / (R0 + z) - R0 * bottom / (R0 + bottom))

    for z in (0.0, -300.0):
        p = hydrostatic(z, P0, bottom, lapsing)
        assert table.pressure(z) == pytest.approx(p, rel=1e-9)
        assert table.density(z) == pytest.approx(p / (R * lapsing(z)), rel=1e-9)


def test_outside_names_the_tables_range_only_when_left(table):
    assert table.outside(200.0, 5000.0) is None
    note = table.outside(0.0, 5000.0)
    assert note is not None
    assert "below 150 m" in note
    assert "standard lapse rate" in note
    assert "above 5600 m" in table.outside(200.0, 6000.0)


def declared(table, start, rate, span, nodes=3, points=41):
    """The density a GEKKO model declares along a steady descent from `start` [m] at `rate` [m/s], and its altitudes."""
    from gekko import GEKKO

    m = GEKKO(remote=False)
    try:
        m.time = np.linspace(0.0, 100.0, points)
        y = m.Var(value=start)
        m.Equation(y.dt() == -rate)
        rho = table.declare(m, y, span=span)
        m.options.IMODE, m.options.NODES = 4, nodes
        m.solve(disp=False)
        return np.asarray(rho.value), start - rate * np.asarray(m.time)
    finally:
        shutil.rmtree(m._path, ignore_errors=True)


def test_the_declared_density_is_the_same_formula_on_a_gekko_model(table):
    # a descent from above the table to below it
    rho, heights = declared(table, 5900.0, 61.3, (-2000.0, 6400.0))
    np.testing.assert_allclose(rho, table.density(heights), rtol=1e-9)


def test_on_a_grid_through_its_rows_each_element_takes_its_own_layers_law(table):
    # a descent at 61.3 m/s from above the table (5600 m) to below it (150 m), a grid point at every row
    from gekko import GEKKO

    start, rate = 5900.0, 61.3
    rows = (start - LEVELS) / rate
    m = GEKKO(remote=False)
    try:
        time = np.union1d(np.linspace(0.0, 100.0, 21), rows)
        m.time = time
        y = m.Var(value=start)
        m.Equation(y.dt() == -rate)
        ends = start - rate * time
        layers = 0.5 * (ends + np.append(ends[1:], ends[-1] - 1.0))  # inside each element's layer
        rho = table.declare(m, y, span=(-2000.0, 6400.0), layers=layers)
        m.options.IMODE, m.options.NODES = 4, 3
        m.solve(disp=False)
        # the layered law has no corners: within their smoothing (5e-9 of ln ρ) of the table's own density
        np.testing.assert_allclose(np.asarray(rho.value), table.density(ends), rtol=1e-8)
    finally:
        shutil.rmtree(m._path, ignore_errors=True)


def test_a_long_table_is_declared_in_pieces_gekko_can_read():
    # 400 rows inside the model's span: one expression of them all would pass GEKKO's 15 000 characters
    from ambiance import Atmosphere

    h = np.linspace(0.0, 8000.0, 400)
    a = Atmosphere(h)
    long = TabulatedAtmosphere(tuple(h), tuple(a.temperature), tuple(a.pressure), tuple(a.density))
    rho, heights = declared(long, 7900.0, 70.0, (-2000.0, 8400.0), nodes=2, points=11)
    np.testing.assert_allclose(rho, long.density(heights), rtol=1e-9)


def test_a_csv_table_reads_back_in_any_column_order(tmp_path, table):
    path = tmp_path / "air.csv"
    rows = zip(table.densities, table.altitudes, table.pressures, table.temperatures, strict=True)
    lines = ["# an atmosphere", "density,altitude,wind_east,pressure,temperature"]
    lines += [f"{d!r},{h!r},3.0,{p!r},{t!r}" for d, h, p, t in rows]
    path.write_text("\n".join(lines) + "\n")
    read = read_atmosphere_table(path)
    assert read.altitudes == table.altitudes
    assert read.densities == table.densities
    assert read.source == str(path)


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("altitude,temperature,pressure\n0,288,101325\n", "no column density"),
        ("altitude,temperature,pressure,density\n0,288,1013.25,1.225\n100,287,1001,1.21\n", "in Pa"),
        ("altitude,temperature,pressure,density\n100,288,101325,1.225\n0,287,100000,1.21\n", "must increase"),
        ("altitude,temperature,pressure,density\n0,288,101325,x\n", "is not a number"),
        # a file's cells are refused by their line, a quote left open ending with it
        (
            "altitude,temperature,pressure,density\n0,288,101325,1.225\n# c\n10,nan,101000,1.22\n",
            "line 4 of .*must be finite",
        ),
        (
            'altitude,temperature,pressure,density\n0,288,101325,1.225\n"10\n",287,101000,1.21\n',
            "line 3 of .* has 1 cells, expected 4$",
        ),
        # a decimal comma: five cells under four columns, which were read shifted
        (
            "altitude,temperature,pressure,density\n0,288,101325,1.225\n2000,275,79495,1,0066\n",
            r"line 3 of .* has 5 cells, expected 4 as its header names \(a decimal written with a comma is two cells",
        ),
        ("altitude,temperature,pressure,density\n0,288,101325,1.225\n", "at least two rows"),
        ("altitude,temperature,pressure,density\n0,-5,101325,1.225\n10,288,101000,1.22\n", "must be > 0"),
        ("", "is empty"),
    ],
)
def test_bad_tables_are_refused_naming_the_option(tmp_path, text, match):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(ParameterError, match=match) as info:
        read_atmosphere_table(path)
    assert info.value.parameter == "atmosphere_table"


def test_short_tables_and_columns_of_different_lengths_are_refused_by_one_rule_naming_the_source():
    from paratrooper.physics.wind import WindTable
    from paratrooper.weather.profile import Profile

    # the wind table's rows by the same rule and words as the atmosphere table's
    with pytest.raises(ParameterError, match=r"^wind_table: the columns in 'wind.csv' must have the same length$"):
        WindTable((0.0, 100.0), (1.0, 2.0), (0.0,), source="wind.csv")
    with pytest.raises(ParameterError, match=r"^wind_table: needs at least two rows in 'wind.csv'$"):
        WindTable((0.0,), (1.0,), (0.0,), source="wind.csv")
    with pytest.raises(ParameterError, match=r"^atmosphere_table: needs at least two rows in 'air.csv'$"):
        TabulatedAtmosphere((0.0,), (288.0,), (101325.0,), (1.225,), source="air.csv")

    with pytest.raises(ParameterError, match=r"^atmosphere_table: the columns in 'air.csv' must have the same length$"):
        TabulatedAtmosphere((0.0, 100.0), (288.0, 287.0), (101325.0, 100129.0), (1.225,), source="air.csv")
    columns = {"pressure": (1e5, 9e4), "altitude": (0.0, 900.0), "wind_north": (1.0, 2.0), "wind_east": (0.0, 0.0)}
    with pytest.raises(ParameterError, match=r"^weather: the columns in 'era5.nc' must have the same length$"):
        Profile(**columns, temperature=(288.0, 282.0), density=(1.2,), source="era5.nc")
    with pytest.raises(ParameterError, match=r"^weather: needs at least two levels in 'era5.nc'$"):
        Profile(**{k: v[:1] for k, v in columns.items()}, temperature=(288.0,), density=(1.2,), source="era5.nc")


def test_a_jump_reads_the_table_as_its_atmosphere_and_writes_it_back(table):
    from paratrooper import Jump

    jump = Jump(
        drag_freefall=None,
        drag_open=None,
        freefall_drag_area=0.5,
        canopy_diameter=7.0,
        canopy_cd=0.56,
        altitude=5000.0,
        atmosphere_table=table,
        ground_elevation=150.0,
    )
    assert jump.air.kind == "table"
    assert jump.flat["atmosphere_table"] is table
    assert Jump.from_dict(jump.to_dict()) == jump
    assert jump.with_(atmosphere="isa").flat["atmosphere_table"] is None  # a kind named replaces the table
    with pytest.raises(ParameterError, match="not both"):
        jump.with_(atmosphere="isa", atmosphere_table=table)
    with pytest.raises(ParameterError, match="drag given as areas"):
        Jump(atmosphere_table=table)
    assert math.isclose(jump.air.density(3000.0), float(table.density(3000.0)))


def test_a_scenario_names_its_atmosphere_table_beside_it(tmp_path, table):
    from paratrooper.scenario.file import load_jump

    rows = zip(table.altitudes, table.temperatures, table.pressures, table.densities, strict=True)
    (tmp_path / "air.csv").write_text(
        "altitude,temperature,pressure,density\n" + "".join(f"{h!r},{t!r},{p!r},{d!r}\n" for h, t, p, d in rows)
    )
    scenario = tmp_path / "jump.toml"
    scenario.write_text(
        "drag_freefall = false\nfreefall_drag_area = 0.5\nground_elevation = 150.0\n"
        'atmosphere = "isa"\natmosphere_table = "air.csv"\n'
    )
    with pytest.raises(ParameterError, match="not both"):
        load_jump(scenario)
    scenario.write_text(
        "drag_freefall = false\nfreefall_drag_area = 0.5\nground_elevation = 150.0\n" + 'atmosphere_table = "air.csv"\n'
    )
    jump = load_jump(scenario)
    assert jump.air.kind == "table"
    assert jump.flat["atmosphere_table"].densities == table.densities
    assert load_jump(scenario, atmosphere="isa").air.kind == "isa"  # an option's kind replaces the file's table


def test_the_command_line_refuses_a_kind_and_a_table_together(tmp_path, capsys):
    from paratrooper.cli.main import main

    code = main(["simulate", "--atmosphere", "isa", "--atmosphere-table", str(tmp_path / "air.csv")])
    assert code == 2
    assert "--atmosphere-table: give either --atmosphere isa or --atmosphere-table" in capsys.readouterr().err


def test_a_fast_jump_under_its_own_wind_rows_and_the_tables_lands_where_scipy_lands(table):
    # the wind bends at other altitudes than the atmosphere's rows: the grid has a point at each of both
    from paratrooper import simulate
    from paratrooper.physics.wind import WindTable

    from .test_weather_use import base_jump, scipy_landing

    wind = WindTable((150.0, 900.0, 2000.0, 3300.0, 5000.0), (2.0, 6.0, 4.5, 9.0, 12.0), (0.0, -3.0, 1.0, 2.5, 0.5))
    # the ground above the lowest row (150 m), so that scipy's steps past the ground stay inside the table
    jump = base_jump(ground=200.0).with_(atmosphere_table=table, wind_table=wind)
    land = simulate(jump).landing
    # scipy, with the test's own interpolation: ln ρ and the wind linear between their own rows
    air = (np.asarray(table.altitudes), np.log(table.densities))
    x, z = scipy_landing(jump, air, (np.asarray(wind.altitude), np.asarray(wind.wind_x), np.asarray(wind.wind_z)))
    # fast's bar against scipy is 1 mm (measured 2.6e-4 m; the atmosphere's slopes 1 % off, intercepts kept: 2.4 cm)
    assert math.hypot(land.x - x, land.z - z) < 1e-3


def test_a_jump_beyond_its_atmosphere_table_is_said_without_a_weather_file(tmp_path, capsys):
    # measured before: the note was printed only under --weather; a jump from 5000 m over a table of 1000 to
    # 3000 m said nothing
    from paratrooper.cli.main import main

    table = tmp_path / "atm.csv"
    table.write_text("altitude,temperature,pressure,density\n1000,281.65,89874.6,1.1116\n3000,268.65,70108.5,0.9091\n")
    argv = ["simulate", "--atmosphere-table", str(table), "--freefall-drag-area", "0.5", "--canopy-diameter", "7"]
    assert main([*argv, "--canopy-cd", "0.56", "--duration", "ground", "--fidelity", "fast", "--quiet"]) == 0
    out = capsys.readouterr()
    notes = [line for line in (out.out + out.err).splitlines() if line.startswith("note: ")]
    assert len(notes) == 1
    assert "covers 1000 to 3000 m" in notes[0]
