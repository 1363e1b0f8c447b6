"""A profile as the jump's wind and atmosphere: the same landing as its wind table and atmosphere table, and scipy's."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from paratrooper import Jump, Numerics, ParameterError, simulate
from paratrooper.physics.atmosphere import TabulatedAtmosphere, read_atmosphere_table
from paratrooper.physics.wind import MAX_HELD_BELOW, read_wind_table
from paratrooper.weather.profile import Profile
from paratrooper.weather.use import profile_wind, sweep_times, weather_jump, weather_notes

HEADING = 75.0  # the aircraft's true track [degrees]
FAST_BAR = 1e-3  # m: the landing error the fast fidelity is held to against scipy (docs/models.md)
R_AIR = 287.05287


def make_profile(shift=0.0, member=None, top=6500.0):
    """A hand-made profile: 12 levels from 80 m to `top`, the wind veering and growing with height.

    The temperature falls 6 K/km with an inversion; the pressure is the
    hydrostatic one of that temperature (trapezoids in ln p), the density
    p/(R·T) less 0.5 % for humidity. `shift` [m/s] adds to the wind toward the east (another member).
    """
    altitude = np.linspace(80.0, top, 12)
    temperature = 290.0 - 0.006 * (altitude - 80.0) + 2.0 * np.exp(-(((altitude - 900.0) / 300.0) ** 2))
    log_p = [math.log(101000.0)]
    for i in range(1, altitude.size):
        mean_t = 0.5 * (temperature[i] + temperature[i - 1])
        log_p.append(log_p[-1] - 9.80665 * (altitude[i] - altitude[i - 1]) / (R_AIR * mean_t))
    pressure = np.exp(log_p)
    density = pressure / (R_AIR * temperature) * 0.995
    speed = 4.0 + 2.5e-3 * altitude
    toward = np.radians(60.0 + 0.01 * altitude)  # the direction the air moves toward, veering
    return Profile(
        pressure=tuple(pressure),
        altitude=tuple(altitude),
        wind_north=tuple(speed * np.cos(toward)),
        wind_east=tuple(speed * np.sin(toward) + shift),
        temperature=tuple(temperature),
        density=tuple(density),
        source="hand-made.nc",
        lat=45.0,
        lon=7.0,
        time="2020-02-22T06:00:00Z",
        member=member,
    )


def base_jump(fidelity="fast", ground=150.0):
    return Jump(
        drag_freefall=None,
        drag_open=None,
        freefall_drag_area=0.55,
        canopy_diameter=7.0,
        canopy_cd=0.56,
        added_mass=0.0,
        altitude=4000.0,
        aircraft_speed=45.0,
        deploy_time=None,
        deploy_altitude=1200.0,
        duration=math.inf,
        drag_law="vector",
        ground_elevation=ground,
        name="weather",
        numerics=Numerics(fidelity=fidelity),
    )


def write_tables(tmp_path, profile):
    """The profile as a speed,direction wind table and an atmosphere table, written by the test itself."""
    wind = tmp_path / "wind.csv"
    lines = ["altitude,speed,direction"]
    for h, n, e in zip(profile.altitude, profile.wind_north, profile.wind_east, strict=True):
        lines.append(f"{h!r},{math.hypot(n, e)!r},{math.degrees(math.atan2(-e, -n)) % 360.0!r}")
    wind.write_text("\n".join(lines) + "\n")
    air = tmp_path / "air.csv"
    rows = zip(profile.altitude, profile.temperature, profile.pressure, profile.density, strict=True)
    air.write_text(
        "altitude,temperature,pressure,density\n" + "".join(f"{h!r},{t!r},{p!r},{d!r}\n" for h, t, p, d in rows)
    )
    return wind, air


@pytest.mark.parametrize("heading", [math.nan, 450.0, -90.0, "90"])
def test_the_profiles_wind_takes_a_true_track_by_the_one_rule(heading):
    # measured before: NaN was blamed on the file's wind_x column; 450 and -90 were wrapped without a word
    from paratrooper.errors import ParameterError

    with pytest.raises(ParameterError, match="^heading: must be a finite number >= 0 and <= 360"):
        profile_wind(make_profile(), heading)


def test_the_profiles_wind_is_the_speed_direction_tables_with_the_heading(tmp_path):
    profile = make_profile()
    wind, _ = write_tables(tmp_path, profile)
    table = read_wind_table(wind, HEADING, on_map=True)
    own = profile_wind(profile, HEADING)
    np.testing.assert_allclose(own.wind_x, table.wind_x, rtol=0, atol=1e-12)
    np.testing.assert_allclose(own.wind_z, table.wind_z, rtol=0, atol=1e-12)
    # and the components are the map's winds turned into the track's axes (x along the track, z to its right)
    psi = math.radians(HEADING)
    n, e = np.asarray(profile.wind_north), np.asarray(profile.wind_east)
    np.testing.assert_allclose(own.wind_x, n * math.cos(psi) + e * math.sin(psi), atol=1e-12)
    np.testing.assert_allclose(own.wind_z, -n * math.sin(psi) + e * math.cos(psi), atol=1e-12)


def test_below_the_lowest_level_the_wind_is_held_down_to_the_ground():
    profile = make_profile()
    jump = weather_jump(base_jump(ground=20.0), profile, HEADING)
    wx, wz = jump.wind.at(np.array([20.0, 50.0, 80.0]))
    assert wx[0] == wx[2]
    assert wz[1] == wz[2]
    notes = weather_notes(jump, profile)
    assert any("held" in n for n in notes), notes
    assert any("below 80 m" in n for n in notes), notes  # the atmosphere continued down to the ground


def test_a_ground_more_than_the_margin_below_the_lowest_level_is_refused_naming_both():
    # the lowest level at 80 m: a ground at -171 m would fly 251 m of a wind no level gives
    with pytest.raises(
        ParameterError, match="^weather: the ground at -171.0 m is 251.0 m below the lowest level"
    ) as info:
        weather_jump(base_jump(ground=-171.0), make_profile(), HEADING)
    assert "give the ground's elevation (--ground-elevation)" in info.value.message


def test_a_ground_the_margin_below_the_lowest_level_is_flown_with_the_wind_held():
    assert MAX_HELD_BELOW == 250.0  # the margin the tests below are written for
    jump = weather_jump(base_jump(ground=80.0 - MAX_HELD_BELOW), make_profile(), HEADING)
    notes = weather_notes(jump, make_profile())
    assert "the wind below the lowest level (80 m) is held at its value there, down to the ground at -170 m" in notes


def test_a_profile_below_the_exit_is_refused_naming_both_heights():
    with pytest.raises(ParameterError, match="reaches 3000 m, below the exit altitude 4000 m") as info:
        weather_jump(base_jump(), make_profile(top=3000.0), HEADING)
    assert info.value.parameter == "weather"


def test_the_weather_jump_lands_where_its_wind_and_atmosphere_tables_land(tmp_path):
    profile = make_profile()
    wind, air = write_tables(tmp_path, profile)
    under_weather = weather_jump(base_jump(), profile, HEADING)
    under_tables = base_jump().with_(
        wind_table=read_wind_table(wind, HEADING, on_map=True), atmosphere_table=read_atmosphere_table(air)
    )
    a, b = simulate(under_weather).landing, simulate(under_tables).landing
    assert math.hypot(a.x - b.x, a.z - b.z) < 0.01


def reference_landing(profile, jump):
    """scipy's landing of `jump` in the profile's own numbers: winds turned by the heading, ln ρ linear between levels."""
    h = np.asarray(profile.altitude)
    psi = math.radians(HEADING)
    n, e = np.asarray(profile.wind_north), np.asarray(profile.wind_east)
    wx, wz = n * math.cos(psi) + e * math.sin(psi), -n * math.sin(psi) + e * math.cos(psi)
    return scipy_landing(jump, (h, np.log(profile.density)), (h, wx, wz))


def scipy_landing(jump, air, wind):
    """scipy's landing of a `base_jump` with ln ρ linear between the rows of `air` ``(altitudes, ln ρ)``
    and the wind between the rows of `wind` ``(altitudes, toward +x, toward +z)``: the test's own numbers."""
    area = {"free": 0.55, "open": 0.56 * math.pi * 7.0**2 / 4.0}
    mass, g = jump.jumper.mass, jump.gravity

    def rhs(phase):
        def f(t, s):
            rho = math.exp(np.interp(s[1], *air))
            ux, uz = s[3] - np.interp(s[1], wind[0], wind[1]), s[5] - np.interp(s[1], wind[0], wind[2])
            speed = math.sqrt(ux * ux + s[4] ** 2 + uz * uz)
            k = 0.5 * rho * area[phase] * speed / mass
            return [s[3], s[4], s[5], -k * ux, -k * s[4] - g, -k * uz]

        return f

    def level(value):
        def event(t, s):
            return s[1] - value

        event.terminal, event.direction = True, -1
        return event

    opts = dict(method="DOP853", rtol=1e-11, atol=1e-9)
    s0 = [0.0, jump.exit.altitude, 0.0, jump.exit.speed, 0.0, 0.0]
    free = solve_ivp(rhs("free"), (0.0, 1e4), s0, events=[level(jump.flat["deploy_altitude"])], **opts)
    down = solve_ivp(rhs("open"), (free.t[-1], 1e4), free.y[:, -1], events=[level(jump.ground_elevation)], **opts)
    return down.y[0, -1], down.y[2, -1]


def test_the_weather_jump_lands_where_scipy_lands_with_the_profiles_own_numbers():
    profile = make_profile()
    jump = weather_jump(base_jump(), profile, HEADING)
    land = simulate(jump).landing
    x, z = reference_landing(profile, jump)
    assert math.hypot(land.x - x, land.z - z) < FAST_BAR  # measured 1.8e-4 m


def test_at_fast_a_profiles_atmosphere_is_declared_in_the_layers_between_its_levels(monkeypatch):
    # on a grid with a point at each level the jump crosses, each element's ln ρ is its layer's line
    declared = []
    original = TabulatedAtmosphere.declare

    def spy(self, m, y, **options):
        declared.append(options.get("layers") is not None)
        return original(self, m, y, **options)

    monkeypatch.setattr(TabulatedAtmosphere, "declare", spy)
    simulate(weather_jump(base_jump(), make_profile(), HEADING))
    assert declared, "no atmosphere table was declared"
    assert all(declared), f"{declared.count(False)} of {len(declared)} models declared the table's corners"


@pytest.mark.parametrize(
    ("start", "end", "every", "parameter", "match"),
    [
        ("2020-02-22T06:00Z", "2020-02-22T05:00Z", "1h", "end", "^end: end .* must not be before start "),
        ("2020-02-22T06:00Z", "2020-02-22T08:00Z", "0h", "every", "^every: must be a duration from 1 s to "),
        # measured before: an OverflowError (timedelta.max's seconds, as a float, round up past it)
        ("2020-02-22T06:00Z", "2020-02-22T08:00Z", "1000000000d", "every", "^every: must be a duration from 1 s to "),
        ("2020-02-22T06:00Z", "2020-02-22T08:00Z", "86400000000000s", "every", "^every: must be a duration from "),
        # measured before: "must be a positive duration", of a positive one written with an exponent
        ("2020-02-22T06:00Z", "2020-02-22T08:00Z", "1e308s", "every", "^every: must be a duration from 1 s to "),
        ("2020-02-22T06:00Z", "2020-02-22T08:00Z", "1e-400s", "every", "^every: must be a duration from 1 s to "),
        ("2020-02-22T06:00Z", "2020-02-22T08:00Z", "-1h", "every", "positive duration"),
        ("2020-02-22T06:00Z", "2020-02-22T08:00Z", "soon", "every", "positive duration"),
        ("yesterday", "2020-02-22T08:00Z", "1h", "start", "ISO 8601"),
    ],
)
def test_bad_sweeps_are_refused(start, end, every, parameter, match):
    # named by the keywords (a notebook user was told of --every and of a parameter 'times' it does not have)
    with pytest.raises(ParameterError, match=match) as info:
        sweep_times(start, end, every)
    assert info.value.parameter == parameter


def test_a_sweep_of_too_many_times_asks_for_a_longer_step_by_its_keyword():
    # measured before: "times: plans 525601 times, at most 169: give a longer --every"
    with pytest.raises(ParameterError, match=r"^every: plans 525601 times, at most 169: give a longer every$"):
        sweep_times("2020-01-01T00:00Z", "2020-12-31T00:00Z", "1min")


def test_the_command_lines_sweep_is_named_by_its_options():
    from paratrooper.weather.use import SWEEP_OPTIONS

    with pytest.raises(
        ParameterError, match=r"^--times: END \(2020-02-22T05:00:00Z\) must not be before START"
    ) as info:
        sweep_times("2020-02-22T06:00Z", "2020-02-22T05:00Z", "1h", names=SWEEP_OPTIONS)
    assert info.value.parameter == "--times"


def test_a_sweep_takes_both_ends_every_step():
    assert sweep_times("2020-02-22T06:00Z", "2020-02-22T08:00:00+00:00", "30min") == [
        "2020-02-22T06:00:00Z",
        "2020-02-22T06:30:00Z",
        "2020-02-22T07:00:00Z",
        "2020-02-22T07:30:00Z",
        "2020-02-22T08:00:00Z",
    ]


def fake_dispersion(member, x, z):
    from paratrooper.planning.dispersion import OUTPUTS, DispersionResult
    from paratrooper.planning.uncertainty import Choice

    n = member.size
    outputs = {k: np.full(n, np.nan) for k in OUTPUTS}
    outputs.update(landing_x=x, landing_z=z)
    return DispersionResult(
        base=base_jump(),
        uncertainty={"member": Choice(tuple(float(m) for m in np.unique(member)))},
        seed=0,
        inputs={"member": member.astype(float)},
        status=np.full(n, "ok"),
        outputs=outputs,
        errors={},
    )


def test_the_forecasts_share_is_the_between_member_variance_over_the_whole():
    from paratrooper.planning.dispersion import forecast_share

    # 10 members whose mean landings are spread by 20 m along x (variance 400 m²), each sample scattered
    # by 10 m on both axes (variance 200 m²): the forecast's share of the variance is 400/600
    rng = np.random.default_rng(7)
    centres = np.linspace(-1.0, 1.0, 10)
    centres = 20.0 * (centres - centres.mean()) / centres.std()
    member = rng.integers(0, 10, 40000)
    x = centres[member] + rng.normal(0.0, 10.0, member.size)
    z = rng.normal(0.0, 10.0, member.size)
    share = forecast_share(fake_dispersion(member, x, z))
    assert share["share"] == pytest.approx(400.0 / 600.0, abs=0.01)
    assert share["members"] == 10
    # members that all land alike: the estimate takes out the scatter of their means (near 0, never below)
    same = forecast_share(fake_dispersion(member, rng.normal(0.0, 10.0, member.size), z))
    assert 0.0 <= same["share"] < 0.005


def test_a_release_point_converges_where_the_geodesics_azimuth_is_rounded():
    from paratrooper.io.geo import GeoPoint, TrackFrame, inverse
    from paratrooper.planning.plan import find_carp

    # an offset whose azimuth error alternates at 7e-10 degrees, above the 1e-10 asked for
    target, offset = GeoPoint(39.45, -8.3), (324.43495506361427, 121.65390333470387)
    carp = find_carp(target, 40.0, offset)
    landed = TrackFrame(carp, 40.0).point(*offset)
    assert inverse(target, landed.lat, landed.lon)[0] < 1e-6


@pytest.mark.slow
def test_a_sweep_plans_each_time_as_that_times_plan_alone():
    from paratrooper.io.geo import GeoPoint
    from paratrooper.planning.plan import DropZone, plan_drop, plan_sweep
    from paratrooper.planning.uncertainty import Normal

    # three times, planned two at a time on one pool: each must be the plan of its time alone
    shifts = {"2020-02-22T06:00Z": 0.0, "2020-02-22T07:00Z": 2.0, "2020-02-22T08:00Z": -1.5}

    def jump_at(time):
        return weather_jump(base_jump(), make_profile(shift=shifts[time]), HEADING), None

    target = GeoPoint(45.0, 7.0)
    options = {
        "jumpers": 2,
        "drop_zone": DropZone(radius=150.0),
        "uncertainty": {"wind_scale": Normal(1.0, 0.15)},
        "samples": 3,
    }
    sweep = plan_sweep(list(shifts), jump_at, target, HEADING, seed=5, workers=2, **options)
    assert len(sweep.plans) == len(shifts)
    for time, plan in zip(shifts, sweep.plans, strict=True):
        alone = plan_drop(jump_at(time)[0], target, HEADING, seed=5, workers=1, **options)
        assert plan.carp == alone.carp, time
        assert plan.offset == alone.offset, time
        np.testing.assert_array_equal(plan.dispersion.outputs["landing_x"], alone.dispersion.outputs["landing_x"])
        assert [j.probability.estimate for j in plan.jumpers] == [j.probability.estimate for j in alone.jumpers]
    assert sweep.plans[0].carp != sweep.plans[1].carp  # the wind changed between the times


@pytest.mark.slow
def test_a_jump_under_a_real_file_lands_where_scipy_lands_with_an_independent_reading():
    pytest.importorskip("xarray")
    from paratrooper.weather import read_profile

    from .test_weather import NEW, by_hand

    where = {"lat": 39.41, "lon": -8.37, "time": "2022-10-14T12:20Z"}  # ERA5, between grid points and hours
    jump = weather_jump(base_jump(ground=200.0), read_profile(NEW, **where), HEADING)  # 1000 hPa is at 189 m
    land = simulate(jump).landing
    # the reference: the file read with xarray and interpolated by hand (test_weather.by_hand), integrated by scipy
    hand = by_hand(NEW, where["lat"], where["lon"], where["time"])
    x, z = reference_landing(Profile(**{k: tuple(v) for k, v in hand.items()}), jump)
    assert math.hypot(land.x - x, land.z - z) < FAST_BAR  # measured 1.1e-4 m


def test_the_profiles_wind_is_held_below_its_lowest_level_no_farther_than_a_wind_tables():
    # measured before: a ground 5 km below the lowest level got that level's wind all the way down
    from paratrooper.errors import ParameterError

    profile = make_profile()
    with pytest.raises(ParameterError) as info:
        profile_wind(profile, HEADING, ground=profile.altitude[0] - 5000.0)
    assert info.value.parameter == "weather"


def test_a_step_written_with_an_exponent_is_its_number():
    from datetime import timedelta

    from paratrooper.weather.use import parse_duration

    assert parse_duration("1e3s") == timedelta(seconds=1000)
    assert parse_duration("1.5E0h") == timedelta(minutes=90)
    assert parse_duration("999999999d") == timedelta(days=999999999)
