import dataclasses
import math

import pytest

from paratrooper import REPORT_JUMP, Jump, Numerics, ParameterError, simulate

POSITIVE = ["altitude", "mass", "gravity", "drag_freefall", "drag_open", "air_density"]
NON_NEGATIVE = ["aircraft_speed", "deploy_time"]


def test_report_preset_follows_the_report_code():
    j = REPORT_JUMP
    assert (j.exit.altitude, j.exit.speed, j.jumper.mass, j.gravity) == (5000.0, 50.0, 80.0, 9.81)
    assert (j.flat["drag_freefall"], j.flat["drag_open"], j.flat["deploy_time"], j.duration) == (0.2, 10.0, 60.0, 90.0)
    assert j.numerics == Numerics("accurate", 1.0)


@pytest.mark.parametrize("name", POSITIVE)
@pytest.mark.parametrize("bad", [0.0, -1.0, math.inf, -math.inf, math.nan, "5", True])
def test_positive_parameters_reject_bad_values(name, bad):
    with pytest.raises(ParameterError) as info:
        dataclasses.replace(REPORT_JUMP, **{name: bad})
    assert info.value.parameter == name
    assert str(info.value).startswith(f"{name}: must be a finite number")
    assert "\n" not in str(info.value)


@pytest.mark.parametrize("name", NON_NEGATIVE)
@pytest.mark.parametrize("bad", [-1e-9, math.inf, math.nan, "x"])
def test_non_negative_parameters_reject_bad_values(name, bad):
    with pytest.raises(ParameterError, match=f"^{name}: must be a finite number >= 0"):
        dataclasses.replace(REPORT_JUMP, **{name: bad})


@pytest.mark.parametrize("bad", [0.0, -1.0, -math.inf, math.nan, "5", None])
def test_duration_must_be_positive_or_infinite(bad):
    with pytest.raises(ParameterError, match="^duration: must be a finite number > 0"):
        dataclasses.replace(REPORT_JUMP, duration=bad)
    assert dataclasses.replace(REPORT_JUMP, duration=math.inf).duration == math.inf


PHYSICAL = dict(drag_open=None, canopy_diameter=7.0, canopy_cd=0.56)


@pytest.mark.parametrize(
    ("changes", "match"),
    [
        (dict(drag_open=10.0, canopy_diameter=7.0, canopy_cd=0.56), "^drag_open: give exactly one of drag_open"),
        (dict(drag_open=None), "^drag_open: give exactly one of drag_open"),
        (dict(drag_freefall=0.2, freefall_drag_area=0.5), "^drag_freefall: give exactly one of"),
        (dict(drag_open=None, canopy_diameter=7.0), "^canopy_cd: canopy_diameter and canopy_cd go together"),
        ({**PHYSICAL, "canopy_diameter": -7.0}, "^canopy_diameter: must be a finite number >= 0.1"),
        ({**PHYSICAL, "canopy_cd": 0.0}, "^canopy_cd: must be a finite number >= 0.05"),
        (dict(atmosphere="isa"), "^atmosphere: 'isa' applies to drag given as areas"),
        ({**PHYSICAL, "atmosphere": "mars"}, "^atmosphere: must be one of constant, isa"),
        (dict(drag_law="linear"), "^drag_law: must be one of component, vector"),
        (dict(fill_time="auto"), "^fill_time: 'auto' needs the canopy size"),
        (dict(fill_time=-1.0), "^fill_time: must be a finite number >= 0"),
        (dict(deploy_altitude=6000.0), "^deploy_altitude: must be a finite number > 0 and <= 5000"),
        (dict(deploy_altitude=-5.0), "^deploy_altitude: must be a finite number > 0"),
        (dict(aad_altitude=0.0), "^aad_altitude: must be a finite number > 0"),
        (dict(ground_elevation=6000.0), "^altitude: must be a finite number > 6000"),
        (dict(deploy_time=None), "^deploy_time: give a deploy trigger"),
        (
            dict(fill_time=0.5, numerics=Numerics("report")),
            "^fidelity: 'report' reproduces the report's own model only",
        ),
    ],
)
def test_whole_jump_validation(changes, match):
    with pytest.raises(ParameterError, match=match):
        dataclasses.replace(REPORT_JUMP, **changes)


def test_physical_drag_terms():
    j = dataclasses.replace(REPORT_JUMP, **PHYSICAL, fill_time="auto")
    assert j.drag_terms("open") == (0.0, pytest.approx(0.5 * 0.56 * math.pi * 49 / 4))
    assert j.drag_coefficient("open", 1.0) == pytest.approx(0.5 * 0.56 * math.pi * 49 / 4)
    assert j.drag_terms("freefall") == (0.2, 0.0)


def test_zero_speed_and_immediate_deploy_are_allowed():
    j = dataclasses.replace(REPORT_JUMP, aircraft_speed=0, deploy_time=0)
    assert j.exit.speed == 0.0
    assert isinstance(j.exit.speed, float)


def test_deploy_after_end_is_rejected():
    with pytest.raises(ParameterError, match="^deploy_time: must be before the end"):
        dataclasses.replace(REPORT_JUMP, deploy_time=90.0)


def test_error_is_a_value_error():
    assert issubclass(ParameterError, ValueError)


def test_numerics_validation():
    with pytest.raises(ParameterError, match="^fidelity: must be one of accurate, fast, report"):
        Numerics(fidelity="exact")
    with pytest.raises(ParameterError, match="^output_step: must be a finite number >= 0.05"):
        Numerics(output_step=0)
    with pytest.raises(ParameterError, match="^numerics: must be a Numerics"):
        Jump(numerics={"fidelity": "report"})


def test_an_output_step_under_the_fast_fidelity_is_refused_as_changing_nothing():
    # measured before: accepted, and the step was ignored without a word (the command line refuses it)
    with pytest.raises(ParameterError, match=r"^output_step: spaces the output samples, and the 'fast' fidelity"):
        Numerics(fidelity="fast", output_step=0.5)


def test_the_refusal_of_an_output_step_under_fast_names_the_fidelity_that_uses_it():
    with pytest.raises(ParameterError, match=r"give the fidelity 'accurate' for samples at every output step$"):
        Numerics(fidelity="fast", output_step=0.5)


def test_the_fast_fidelity_takes_the_default_output_step():
    # a jump's own to_dict() gives every key back, the output step's default included
    assert Numerics(fidelity="fast", output_step=1.0) == Numerics(fidelity="fast")


def test_numerics_at_another_fidelity_drop_an_output_step_that_fidelity_ignores():
    # a dispersion's samples run at fast: the base jump's own output step is no choice of theirs
    assert Numerics(output_step=0.5, max_iter=100).at("fast") == Numerics(fidelity="fast", max_iter=100)


def test_numerics_at_a_fidelity_that_samples_keep_the_output_step():
    assert Numerics(output_step=0.5).at("report").output_step == 0.5


def test_name_must_be_text():
    with pytest.raises(ParameterError, match="^name:"):
        Jump(name="")


def test_from_dict_round_trip_and_unknown_keys():
    assert Jump.from_dict(REPORT_JUMP.to_dict()) == REPORT_JUMP
    with pytest.raises(ParameterError, match="^weight: is not a jump parameter"):
        Jump.from_dict({"weight": 80})
    with pytest.raises(ParameterError, match="^numerics.nodes: is not a numerical setting"):
        Jump.from_dict({"numerics": {"nodes": 3}})


@pytest.mark.parametrize(
    ("numerics", "named"),
    [({"fidelity": "bogus"}, "numerics.fidelity"), ({"output_step": -1}, "numerics.output_step")],
)
def test_from_dict_names_a_numerical_setting_by_its_key(numerics, named):
    # the layout's key: a bare "fidelity" is no key of a jump's to_dict
    with pytest.raises(ParameterError) as caught:
        Jump.from_dict({"numerics": numerics})
    assert caught.value.parameter == named


def test_jump_is_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        REPORT_JUMP.mass = 90.0


def test_terminal_speeds():
    assert REPORT_JUMP.terminal_speed_freefall == pytest.approx(math.sqrt(80 * 9.81 / 0.2))
    assert REPORT_JUMP.terminal_speed_open == pytest.approx(math.sqrt(80 * 9.81 / 10))


# --- a jump composed of physics objects -------------------------------------------------

from paratrooper.errors import FlatParameterWarning  # noqa: E402
from paratrooper.physics import (  # noqa: E402
    ConstantAtmosphere,
    DragArea,
    Jumper,
    LogProfile,
    LumpedDrag,
    PowerProfile,
    RoundCanopy,
    StandardAtmosphere,
    Trigger,
    UniformWind,
    VeeredWind,
    WindTable,
)
from paratrooper.scenario.jump import FLAT_ATTRIBUTES, FLAT_PARAMETERS, Exit  # noqa: E402

COMPOSED = Jump(
    exit=Exit(4000.0, 40.0),
    jumper=Jumper(90.0, DragArea(0.5)),
    canopy=RoundCanopy(7.0, 0.56, fill_time="auto"),
    triggers=[Trigger.aad(750.0), Trigger.at_altitude(1500.0)],
    air=StandardAtmosphere(),
    wind=VeeredWind(PowerProfile(3.0, -2.0, exponent=0.2), 1.1, 10.0),
    ground_elevation=100.0,
    duration=math.inf,
    drag_law="vector",
    name="composed",
)
FLAT = dict(
    altitude=4000.0,
    aircraft_speed=40.0,
    mass=90.0,
    drag_freefall=None,
    freefall_drag_area=0.5,
    drag_open=None,
    canopy_diameter=7.0,
    canopy_cd=0.56,
    fill_time="auto",
    deploy_time=None,
    deploy_altitude=1500.0,
    aad_altitude=750.0,
    atmosphere="isa",
    wind_x=3.0,
    wind_z=-2.0,
    wind_profile="power",
    wind_exponent=0.2,
    wind_scale=1.1,
    wind_turn=10.0,
    ground_elevation=100.0,
    duration=math.inf,
    drag_law="vector",
    name="composed",
)
TABLE = WindTable((0.0, 1000.0, 6000.0), (1.0, 3.0, 9.0), (0.0, -2.0, 4.0), "t.csv")


def _read(jump, name):
    """A flat parameter read as an attribute, the flat API: it warns for a name that is not a field of the jump."""
    if name not in FLAT_ATTRIBUTES:
        return getattr(jump, name)
    with pytest.warns(FlatParameterWarning, match=f"^Jump.{name} is deprecated"):
        return getattr(jump, name)


def test_a_composed_jump_is_the_jump_of_its_flat_parameters():
    assert Jump(**FLAT) == COMPOSED
    for name, value in FLAT.items():
        assert _read(COMPOSED, name) == value, name


def test_the_profile_stands_on_the_jumps_ground():
    assert COMPOSED.wind.wind.ground == 100.0
    # at the reference height, 10 m above that ground (the smooth clamp below z0 moves it by ~δ²/(4h), 1e-11 m/s)
    assert COMPOSED.wind.at(110.0)[0] == pytest.approx(COMPOSED.wind.effective.x, rel=1e-10)
    with pytest.raises(ParameterError, match="^ground_elevation: the wind profile stands on ground at 0 m"):
        dataclasses.replace(COMPOSED, wind=LogProfile(3.0, 1.0, ground=0.0))


def test_a_profile_put_on_the_jumps_ground_moves_with_it():
    # measured before: a jump's ground changed (with_, a varied ground_elevation) was refused, "the wind profile
    # stands on ground at 100 m ... give the profile ground=None", though the profile was given none
    moved = COMPOSED.with_(ground_elevation=300.0)
    assert moved.wind.wind.ground == 300.0
    assert moved.wind.at(310.0)[0] == pytest.approx(COMPOSED.wind.at(110.0)[0], rel=1e-12)


def test_a_profile_given_its_own_ground_stays_on_it():
    jump = dataclasses.replace(COMPOSED, wind=LogProfile(3.0, 1.0, ground=100.0))
    with pytest.raises(ParameterError, match="^ground_elevation: the wind profile stands on ground at 100 m"):
        jump.with_(ground_elevation=300.0)


@pytest.mark.parametrize(
    ("keywords", "message"),
    [
        # measured before: "wind_roughness: must be below ...", the roughness the user had not given (its default)
        (
            {"wind_profile": "power", "wind_reference_height": 0.01},
            r"^wind_reference_height: must be above wind_roughness \(0.03 m, the height below which",
        ),
        (
            {"wind_profile": "log", "wind_roughness": 9.0, "wind_reference_height": 5.0},
            "^wind_roughness: must be below",
        ),
    ],
    ids=["reference height given", "roughness given"],
)
def test_a_roughness_above_the_reference_height_names_the_one_given(keywords, message):
    for make in (
        lambda: Jump(drag_law="vector", wind_x=5.0, **keywords),
        lambda: PowerProfile(
            5.0, 0.0, reference_height=keywords["wind_reference_height"], roughness=keywords.get("wind_roughness", 0.03)
        ),
    ):
        with pytest.raises(ParameterError, match=message):
            make()


@pytest.mark.parametrize(
    "jump",
    [
        REPORT_JUMP,
        COMPOSED,
        dataclasses.replace(COMPOSED, wind=TABLE, numerics=Numerics("fast", max_iter=100)),
        dataclasses.replace(COMPOSED, wind=VeeredWind(TABLE, 0.0, -30.0), drag_law="component"),
        dataclasses.replace(COMPOSED, wind=LogProfile(-3.0, 5.0, roughness=0.1)),
        # a constant density beside lumped drag changes nothing, but a jump of objects may hold one
        dataclasses.replace(REPORT_JUMP, deploy_time=None, aad_altitude=700.0, air=ConstantAtmosphere(1.1)),
        dataclasses.replace(REPORT_JUMP, wind_z=2.5, drag_law="vector"),
    ],
    ids=["report", "composed", "table", "table-calm", "log", "aad", "uniform"],
)
def test_to_dict_and_back_is_the_same_jump(jump):
    data = jump.to_dict()
    assert list(data) == list(FLAT_PARAMETERS)
    assert Jump.from_dict(data) == jump
    assert Jump.from_dict(data).to_dict() == data


def test_every_flat_parameter_reads_as_in_to_dict():
    data = COMPOSED.to_dict()
    for name in FLAT_PARAMETERS:
        if name != "numerics":
            assert _read(COMPOSED, name) == data[name], name


def test_replacing_a_flat_parameter_keeps_the_rest():
    heavier = dataclasses.replace(COMPOSED, mass=100.0)
    assert heavier.jumper == Jumper(100.0, DragArea(0.5))
    assert heavier.canopy == COMPOSED.canopy
    assert heavier.wind == COMPOSED.wind
    turned = dataclasses.replace(COMPOSED, wind_turn=-45.0)
    assert turned.wind == VeeredWind(PowerProfile(3.0, -2.0, exponent=0.2, ground=100.0), 1.1, -45.0)


def test_replacing_an_object_keeps_the_rest():
    calm = dataclasses.replace(COMPOSED, wind=UniformWind())
    assert not calm.has_wind
    assert calm.flat["wind_x"] is None
    assert calm.canopy == COMPOSED.canopy


def test_flat_keywords_are_laid_over_the_objects_given():
    jump = Jump(jumper=Jumper(70.0, LumpedDrag(0.25)), deploy_time=50.0)
    assert jump.jumper.mass == 70.0
    assert jump.flat["drag_freefall"] == 0.25
    assert jump.triggers == (Trigger.at_time(50.0),)


@pytest.mark.parametrize(
    ("flat", "composed", "expected"),
    [
        # a scenario's deploy_altitude replaces the report's 60-s pull; in Python it was laid beside it, and the
        # pull at 60 s fired 518 m above the altitude asked for
        (dict(deploy_altitude=1000.0), "triggers", (Trigger.at_altitude(1000.0),)),
        (dict(freefall_drag_area=0.5), "jumper", Jumper(80.0, DragArea(0.5))),
        (dict(canopy_diameter=7.0, canopy_cd=0.56), "canopy", RoundCanopy(7.0, 0.56)),
        # an AAD is a second trigger beside the pull, as in a scenario
        (dict(aad_altitude=300.0), "triggers", (Trigger.at_time(60.0), Trigger.aad(300.0))),
    ],
)
def test_a_flat_keyword_replaces_the_default_it_gives_another_way(flat, composed, expected):
    assert getattr(Jump(**flat), composed) == expected
    assert getattr(dataclasses.replace(REPORT_JUMP, **flat), composed) == expected


def test_the_flat_deploy_altitude_deploys_there():
    # against the report's terminal speed: 1000 m is reached after the fall at sqrt(m g / c)
    result = simulate(Jump(deploy_altitude=1000.0, numerics=Numerics("fast")))
    assert result.deploy.trigger == "altitude"
    assert result.deploy.y == pytest.approx(1000.0, abs=0.01)


def test_unknown_keywords_and_wrong_objects_are_refused():
    with pytest.raises(TypeError, match="unexpected keyword argument 'weight'"):
        Jump(weight=80.0)
    with pytest.raises(ParameterError, match="^canopy: must be a Canopy instance"):
        Jump(canopy=10.0)
    with pytest.raises(ParameterError, match="^wind: must be a Wind instance"):
        Jump(wind=(3.0, 0.0))


def test_triggers_are_normalised_and_checked_against_the_jump():
    assert Jump(triggers={"deploy_time": 30.0}).flat["deploy_time"] == 30.0
    with pytest.raises(ParameterError, match="^aad_altitude: must be a finite number > 0 and <= 5000"):
        Jump(triggers=[Trigger.at_time(30.0), Trigger.aad(6000.0)])
    with pytest.raises(ParameterError, match="^deploy_time: give a deploy trigger"):
        Jump(triggers=())


def test_a_jump_pickles_and_hashes():
    import pickle

    for jump in (REPORT_JUMP, COMPOSED, dataclasses.replace(COMPOSED, wind=TABLE)):
        assert pickle.loads(pickle.dumps(jump)) == jump
        assert hash(jump) == hash(Jump.from_dict(jump.to_dict()))


@pytest.mark.parametrize(
    ("value", "limit", "text"),
    [
        (12.0167, 12.0, "12.02"),
        (11.5, 12.0, "11.5"),
        (12.0, 12.0, "12.0"),
        (200.04, 200.0, "200.04"),
        (3.0, 12.0, "3.0"),
    ],
)
def test_a_value_beside_its_limit_does_not_read_as_the_limit(value, limit, text):
    from paratrooper.validation import beside

    assert beside(value, limit) == text


def test_a_jumps_flat_view_cannot_be_written():
    # REPORT_JUMP.flat["mass"] = 1.0 was taken, and every later result's JSON said 1 kg for a run at 80 kg
    jump = Jump()
    with pytest.raises(TypeError):
        jump.flat["mass"] = 1.0  # type: ignore[index]
    assert REPORT_JUMP.flat["mass"] == 80.0


def test_an_exit_below_sea_level_over_a_ground_lower_still_is_a_jump():
    # measured before: "altitude: must be a finite number > 0" for a 330-m jump at the Dead Sea (ground -430 m)
    jump = Jump(
        ground_elevation=-430.0,
        altitude=-100.0,
        deploy_time=None,
        deploy_altitude=-300.0,
        duration=math.inf,
        atmosphere="isa",
        canopy_diameter=7.0,
        canopy_cd=0.8,
        drag_open=None,
        drag_law="vector",
    )
    result = simulate(jump)
    assert result.landing is not None
    # the steady descent in the ISA's air at -430 m: sqrt(2 m g / (rho Cd S)), rho from the ICAO table's law
    rho = 1.225 * (1 + 0.0065 * 430.0 / 288.15) ** (9.80665 / (287.05287 * 0.0065) - 1)
    steady = math.sqrt(2 * 80.0 * 9.81 / (rho * 0.8 * math.pi * 3.5**2))
    assert result.landing.speed == pytest.approx(steady, rel=1e-3)


def test_an_exit_at_or_below_the_ground_is_still_refused():
    with pytest.raises(ParameterError, match="^altitude: must be a finite number > -430"):
        Jump(ground_elevation=-430.0, altitude=-500.0, deploy_time=None, deploy_altitude=-450.0)


def test_a_zero_typed_as_minus_zero_is_zero():
    """A value checked as a number keeps no sign on zero: shown and written as 0, not -0."""
    jump = dataclasses.replace(REPORT_JUMP, ground_elevation=-0.0)
    assert math.copysign(1.0, jump.ground_elevation) == 1.0
