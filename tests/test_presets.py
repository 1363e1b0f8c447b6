"""Canopy presets against their sources: descent rates across the masses each is set for, and what is printed."""

from __future__ import annotations

import math

import numpy as np
import pytest

from paratrooper import Jump
from paratrooper.cli import main
from paratrooper.physics.glide import MC6, SPORT
from paratrooper.physics.presets import ROUND_PRESETS, SOURCES, T10, T11, canopy_descent, preset_name

FOOT = 0.3048
POUND = 0.45359237
G0 = 9.80665
RHO0 = 1.225

# The sources' own numbers, written here from the citations (docs/validation.md): rates [ft/s] and
# the heaviest all-up weight [lb] put at the top of the range in sea-level air.
MANUALS = {
    "mc6": ((14.5, 18.5), 400.0),  # TM 10-1670-327-23&P; 400 lb: the T-11-series harness
    "t10": ((22.0, 24.0), 360.0),  # FM 3-21.220 as quoted; 360 lb total suspended weight
}


def canopy(name):
    return MC6 if name == "mc6" else ROUND_PRESETS[name]


@pytest.mark.parametrize("name", sorted(MANUALS))
def test_each_preset_descends_inside_its_manuals_range_across_its_masses(name):
    (low, high), heaviest = MANUALS[name]
    # the lightest mass of the range, from the square law v ∝ sqrt(m) of one drag area
    lightest = heaviest * POUND * (low / high) ** 2
    masses = np.linspace(lightest, heaviest * POUND, 25)
    rates = np.array([canopy(name).steady_descent(m, G0, RHO0) for m in masses]) / FOOT
    assert np.all(rates >= low * (1 - 1e-9)), (rates.min(), low)
    assert np.all(rates <= high * (1 + 1e-9)), (rates.max(), high)
    assert rates[0] == pytest.approx(low, rel=1e-9)
    assert rates[-1] == pytest.approx(high, rel=1e-9)
    assert SOURCES[name].masses == pytest.approx((lightest, heaviest * POUND), rel=1e-12)


def test_the_t11_descends_at_its_one_published_figure():
    # about 19 ft/s for a 385-lb jumper; no range of rates was read
    assert T11.steady_descent(385 * POUND, G0, RHO0) / FOOT == pytest.approx(19.0, rel=1e-9)


def test_round_presets_are_their_sizes():
    assert T10.diameter == pytest.approx(35 * FOOT)
    # 28 % more area than the T-10
    assert T11.diameter**2 / T10.diameter**2 == pytest.approx(1.28)


def test_a_round_canopys_descent_goes_as_the_root_of_mass_over_density():
    v = T10.steady_descent(150.0, G0, 1.0)
    assert T10.steady_descent(600.0, G0, 0.5) == pytest.approx(v * math.sqrt(8.0), rel=1e-12)
    area = T10.cd * math.pi * T10.diameter**2 / 4
    assert v == pytest.approx(math.sqrt(2 * 150.0 * G0 / (1.0 * area)), rel=1e-12)


def test_a_glides_sink_is_its_trim_sink_scaled_by_wing_loading_and_density():
    # MC-6: 16.5 ft/s at its reference mass at sea level
    assert MC6.steady_descent(MC6.reference_mass, G0, RHO0) == pytest.approx(16.5 * FOOT, rel=1e-12)
    assert MC6.steady_descent(4 * MC6.reference_mass, G0, RHO0 / 4) == pytest.approx(4 * 16.5 * FOOT, rel=1e-12)


def test_the_sport_preset_is_the_median_of_the_shared_logs_fits():
    # the six fits printed by scripts/sport_canopy.py (docs/validation.md): airspeed [m/s], glide ratio
    fits = [(17.13, 2.24), (18.20, 2.64), (15.31, 2.66), (14.36, 2.20), (12.98, 2.59), (13.40, 2.68)]
    airspeed, glide = np.median(fits, axis=0)
    # the table rounds each fit to 0.01
    assert SPORT.airspeed == pytest.approx(airspeed, abs=0.01)
    assert SPORT.glide_ratio == pytest.approx(glide, abs=0.01)


def test_a_preset_is_recognised_whatever_its_programme():
    assert preset_name(MC6.with_(heading_programme=45.0, fill_time=1.0)) == "mc6"
    assert preset_name(MC6.with_(airspeed=6.0)) is None
    assert preset_name(T11) == "t11"


def test_the_mc6_simulated_at_136_kg_descends_inside_its_tm():
    jump = Jump(glide_canopy="mc6", drag_law="vector", mass=136.0, altitude=1200.0, deploy_time=3.0, duration=60.0)
    from paratrooper.gekko.simulation import simulate

    result = simulate(jump)
    assert 14.5 <= -result.final.vy / FOOT <= 18.5
    assert canopy_descent(jump)["inside"] is True


@pytest.mark.slow
def test_simulate_states_the_descent_at_the_jumps_own_mass(capsys):
    assert main(["simulate", "--canopy", "mc6", "--mass", "136", "--duration", "70"]) == 0
    out = capsys.readouterr().out
    assert "at this jump's 136 kg" in out
    assert "16.0 ft/s" in out
    assert "preset MC-6: 14.5-18.5 ft/s at 111-181 kg" in out
    assert "outside" not in out
    assert main(["simulate", "--canopy", "mc6", "--duration", "70"]) == 0  # the report's 80 kg
    assert "this jump's mass is outside the masses the preset is set for" in capsys.readouterr().out


def test_a_round_preset_refuses_the_gliding_options(capsys):
    assert main(["simulate", "--canopy", "t10", "--glide-ratio", "2"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0
    assert "--canopy" in err


def test_a_canopy_with_less_drag_than_the_jumper_is_warned_of(capsys):
    # m·g = c·v² at the steady speed: 90 kg at g = 9.8 under c = 0.001 and 0.25 kg/m
    args = ["simulate", "--mass", "90", "--gravity", "9.8", "--drag-freefall", "0.25", "--duration", "80"]
    assert main([*args, "--drag-open", "0.001"]) == 0
    warnings = [line for line in capsys.readouterr().out.splitlines() if line.startswith("warning:")]
    assert len(warnings) == 1
    assert f"{math.sqrt(90 * 9.8 / 0.001):.2f} against {math.sqrt(90 * 9.8 / 0.25):.2f} m/s" in warnings[0]
    assert "its drag is below the jumper's own" in warnings[0]


def test_a_canopy_that_slows_the_jumper_gets_no_warning(capsys):
    args = ["simulate", "--mass", "90", "--gravity", "9.8", "--drag-freefall", "0.25", "--duration", "80"]
    assert main([*args, "--drag-open", "12"]) == 0
    assert "warning:" not in capsys.readouterr().out
    # the warning's threshold is the free fall's own steady speed: just above it, no warning
    descent = canopy_descent(Jump(mass=90.0, gravity=9.8, drag_freefall=0.25, drag_open=0.2501))
    assert descent["rate"] < descent["freefall_rate"]
    assert descent["freefall_rate"] == pytest.approx(math.sqrt(90 * 9.8 / 0.25), rel=1e-12)


def test_a_canopy_diameter_in_its_range_is_not_refused_by_the_area_it_makes(capsys):
    # 0.2 m is inside the diameter's range (0.1 to 100 m); its drag area, π/4·0.2²·0.5 = 0.0157 m², was
    # checked against the diameter's range and refused as "--canopy-diameter ... [m²]"
    args = ["simulate", "--mass", "90", "--gravity", "9.8", "--drag-freefall", "0.25", "--duration", "80"]
    assert main([*args, "--canopy-diameter", "0.2", "--canopy-cd", "0.5", "--air-density", "1.2"]) == 0
    out = capsys.readouterr().out
    area = math.pi / 4 * 0.2**2 * 0.5
    rate = math.sqrt(2 * 90 * 9.8 / (1.2 * area))
    assert f"warning: the canopy descends no slower than the jumper falls without it ({rate:.2f} against" in out


def test_a_mass_inside_the_presets_range_in_thin_air_is_said_as_the_mass_it_descends_as():
    # a T-10 at 140 kg (its source: 137-163 kg at sea level) over ground at 2000 m in the standard atmosphere:
    # measured before, "this jump's mass is outside the masses the preset is set for" beside 137-163 kg
    from paratrooper.physics.presets import T10, descent_text

    jump = Jump(canopy=T10, mass=140.0, atmosphere="isa", altitude=2400.0, ground_elevation=2000.0, deploy_time=1.0)
    density = 1.225 * (1.0 - 2000.0 / 44330.8) ** 4.2559  # the ISA troposphere, independent of the package's
    text = descent_text(canopy_descent(jump))
    assert f"descends as {140.0 * 1.225 / density:.0f} kg would in 1.225 kg/m³" in text
