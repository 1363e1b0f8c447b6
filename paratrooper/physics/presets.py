"""Canopy presets and their sources: what each was set from, and over which masses it holds.

A preset is a canopy whose drag comes from published numbers. Each holds a
:class:`Source`: the citation, the descent rates it gives, the all-up masses
and the air density at which the preset descends inside those rates, and a
note on what could not be read. :func:`descent_note` states, for a jump, the
steady descent rate at the jump's own mass beside its canopy's source, so that
the mass a preset assumes is never hidden.

Notes
-----
Under a round canopy the weight balances the drag, ``m·g = ½·ρ·v²·C_D·S``,
so ``v = sqrt(2·m·g/(ρ·C_D·S))``: with one drag area the descent rate goes as
the square root of the mass over the density. A manual's range
``v_lo … v_hi`` is then one drag area's only if its masses and densities span
``(m/ρ)_hi/(m/ρ)_lo ≤ (v_hi/v_lo)²``. Each round preset's drag area is set so
that its heaviest published all-up mass descends at the top of the published
range in sea-level air (1.225 kg/m³, g₀ = 9.80665 m/s²):
``C_D·S = 2·m_hi·g₀/(ρ₀·v_hi²)``; the range's bottom is then reached at
``m_lo = m_hi·(v_lo/v_hi)²``, and the preset is inside the range for every
mass from ``m_lo`` to ``m_hi`` at sea level. Thinner air at a drop zone's
altitude moves that mass range down by the density ratio.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

from paratrooper.errors import ParameterError
from paratrooper.physics.atmosphere import SEA_LEVEL_DENSITY, STANDARD_GRAVITY
from paratrooper.physics.canopy import Canopy, RoundCanopy
from paratrooper.physics.drag import balancing_drag_area, steady_speed
from paratrooper.physics.glide import (
    FOOT,
    MC6_HEAVIEST,
    POUND,
    PRESETS,
    RAM_AIR,
    SPORT,
    GlideCanopy,
)


@dataclass(frozen=True)
class Source:
    """Where a preset's numbers come from, and the masses over which it reproduces them.

    Parameters
    ----------
    label : str
        The preset's name for the outputs.
    citation : str
        The source of its numbers.
    rates : tuple of float
        The published descent rates, lowest and highest [m/s] (equal for one figure).
    masses : tuple of float
        All-up masses [kg] over which the preset descends inside `rates` at `density`.
    density : float
        Air density of `masses` [kg/m³].
    note : str
        What the source says and what could not be read.
    """

    label: str
    citation: str
    rates: tuple[float, float]
    masses: tuple[float, float]
    density: float
    note: str


def round_drag_area(mass: float, rate: float) -> float:
    """The drag area [m²] at which `mass` [kg] descends at `rate` [m/s] in sea-level air: ``2·m·g₀/(ρ₀·v²)``."""
    return balancing_drag_area(mass, STANDARD_GRAVITY, SEA_LEVEL_DENSITY, rate)


def _round(diameter: float, mass: float, rate: float) -> RoundCanopy:
    """A round canopy of nominal `diameter` [m] whose drag area puts `mass` [kg] at `rate` [m/s] at sea level."""
    return RoundCanopy(diameter, round_drag_area(mass, rate) / (math.pi * diameter**2 / 4.0), fill_time="auto")


#: The T-10's published limit: 360 lb of total suspended weight [kg].
T10_HEAVIEST = 360.0 * POUND
#: A T-10-like parabolic canopy, 35 ft nominal diameter; 24 ft/s at 360 lb at sea level.
T10 = _round(35.0 * FOOT, T10_HEAVIEST, 24.0 * FOOT)
#: The one T-11 figure tied to a weight: about 19 ft/s for a 385-lb jumper [kg], [m/s].
T11_POINT = (385.0 * POUND, 19.0 * FOOT)
#: A T-11-like canopy: 28 % more area than the T-10 (a nominal 39.6 ft), 19 ft/s at 385 lb at sea level.
T11 = _round(35.0 * FOOT * math.sqrt(1.28), *T11_POINT)

#: The round presets by name, for the command line.
ROUND_PRESETS: dict[str, RoundCanopy] = {"t10": T10, "t11": T11}


def _range_at_top(label: str, citation: str, low: float, high: float, heaviest: float, note: str) -> Source:
    return Source(label, citation, (low, high), (heaviest * (low / high) ** 2, heaviest), SEA_LEVEL_DENSITY, note)


#: Each preset's source, by name.
SOURCES: dict[str, Source] = {
    "mc6": _range_at_top(
        "MC-6",
        "US Army TM 10-1670-327-23&P, MC-6 Personnel Parachute System, Theory of Operation",
        14.5 * FOOT,
        18.5 * FOOT,
        MC6_HEAVIEST,
        "the TM (read at parachutemanuals.tpub.com) gives 14.5-18.5 ft/s 'depending on the jumper's total "
        "weight and drop altitude', a forward speed of 10 kn and a 360-degree turn in 5 s, but no weights; "
        "the 400-lb top is the T-11 harness's capacity (secondary sources: Army Times 2009, Wikipedia)",
    ),
    "t10": _range_at_top(
        "T-10",
        "FM 3-21.220 as quoted by Wikipedia, 'T-10 parachute' (the manual's paragraph was not read)",
        22.0 * FOOT,
        24.0 * FOOT,
        T10_HEAVIEST,
        "22-24 ft/s 'depending upon air density and the jumper's total weight', 360 lb of total suspended "
        "weight (Army Times, reposted, gives the same); GlobalSecurity and FM 57-220 as quoted give 19-23 ft/s; "
        "no manual's descent paragraph (FM 3-21.220, TM 10-1670-293-23&P) was found: no primary figure",
    ),
    "t11": Source(
        "T-11",
        "F. Coppola (US Army PM Clothing and Individual Equipment) quoted by Wired's Danger Room, 2008",
        (T11_POINT[1], T11_POINT[1]),
        (T11_POINT[0], T11_POINT[0]),
        SEA_LEVEL_DENSITY,
        "about 19 ft/s for a 385-lb jumper, the one figure tied to a weight (PEO Soldier: 19 ft/s for the "
        "95th-percentile soldier; Army News Service 2007 and Army Times: 18 ft/s, no weight, loads up to "
        "400 lb); TM 10-1670-326-23&P was not found: no primary figure and no range of rates is known",
    ),
    "ram-air": Source(
        "ram-air (student)",
        "Meyer & Poynter, The Skydiving Handbook, chapter 6",
        (RAM_AIR.sink_rate, RAM_AIR.sink_rate),
        (RAM_AIR.reference_mass, RAM_AIR.reference_mass),
        SEA_LEVEL_DENSITY,
        "about 20 mph forward and a 3-to-1 glide ratio with the toggles up; the jumper's mass is not given "
        f"(taken as {RAM_AIR.reference_mass:g} kg)",
    ),
    "sport": Source(
        "sport ram-air (median of the shared logs' canopy fits)",
        "paratrooper fit --canopy-flight on six skydives of the shared FlySight logs (scripts/sport_canopy.py)",
        (SPORT.sink_rate, SPORT.sink_rate),
        (SPORT.reference_mass, SPORT.reference_mass),
        SEA_LEVEL_DENSITY,
        "the median airspeed and glide ratio of the fits; the jumpers' masses are not known "
        f"(taken as {SPORT.reference_mass:g} kg)",
    ),
}


def preset_name(canopy: Canopy) -> str | None:
    """The name of the preset `canopy` is (whatever its heading programme and fill time), or None."""
    if isinstance(canopy, GlideCanopy):
        for name, preset in PRESETS.items():
            same = (canopy.airspeed, canopy.glide_ratio, canopy.reference_mass, canopy.reference_density)
            if same == (preset.airspeed, preset.glide_ratio, preset.reference_mass, preset.reference_density):
                return name
    if isinstance(canopy, RoundCanopy):
        for name, round_preset in ROUND_PRESETS.items():
            if (canopy.diameter, canopy.cd) == (round_preset.diameter, round_preset.cd):
                return name
    return None


def round_preset(name: str, fill_time: float | str | None = None, added_mass: float | str | None = None) -> RoundCanopy:
    """A round preset by name (:data:`ROUND_PRESETS`), with its own fill time and added mass unless given."""
    if name not in ROUND_PRESETS:
        raise ParameterError("canopy", f"must be one of {', '.join(ROUND_PRESETS)}, got {name!r}")
    preset = ROUND_PRESETS[name]
    if fill_time is None and added_mass is None:
        return preset
    return RoundCanopy(
        preset.diameter,
        preset.cd,
        preset.fill_time if fill_time is None else fill_time,
        preset.added_mass if added_mass is None else added_mass,
    )


def canopy_descent(jump: Any) -> dict[str, Any]:
    """The steady descent rate under the jump's canopy at its own mass, in the ground's air, beside its source.

    Returns
    -------
    dict
        ``rate`` [m/s] at ``mass`` [kg], ``gravity`` [m/s²] and ``density``
        [kg/m³] (the jump's air at its ground elevation); ``preset`` (its
        name, or None) and, for a preset, ``source`` (:class:`Source` as a
        dict) and ``inside`` (whether the jump's mass is within the masses the
        preset is set for; a mass scaled by ``ρ_source/ρ`` for another density);
        ``freefall_rate`` [m/s], the jumper's steady speed in free fall in
        the same air, which a canopy's descent must be below: the canopy's
        drag replaces the jumper's own in the model, and no canopy has less
        drag than the body it carries.
    """
    density = float(jump.air.density(jump.ground_elevation))
    rate = jump.canopy.steady_descent(jump.jumper.mass, jump.gravity, density)
    name = preset_name(jump.canopy)
    out: dict[str, Any] = {
        "rate": rate,
        "freefall_rate": steady_speed(jump.jumper.mass, jump.gravity, jump.drag_coefficient("freefall", density)),
        "mass": float(jump.jumper.mass),
        "gravity": float(jump.gravity),
        "density": density,
        "preset": name,
        "source": None,
        "inside": None,
    }
    if name is not None:
        source = SOURCES[name]
        equivalent = _equivalent_mass(jump.jumper.mass, density, source.density)
        low, high = source.masses
        out["source"] = dataclasses.asdict(source)
        out["inside"] = bool(low * (1 - 1e-9) <= equivalent <= high * (1 + 1e-9))
    return out


def _equivalent_mass(mass: float, density: float, source_density: float) -> float:
    """The mass [kg] that descends in `source_density` [kg/m³] as `mass` [kg] does in `density` [kg/m³].

    A steady descent holds ``m·g = ½ρ·C_D·S·v²``: at another density the same
    descent is that of the mass scaled by the density ratio.
    """
    return mass * source_density / density


def descent_text(descent: dict[str, Any]) -> str:
    """A jump's :func:`canopy_descent` as text: one line (the rate at its mass and, for a preset, its source's range), and a warning line below it if the canopy does not slow the jumper."""
    rate = descent["rate"]
    text = (
        f"steady descent under the canopy at this jump's {descent['mass']:g} kg in the ground's air "
        f"({descent['density']:.4g} kg/m³): {rate:.2f} m/s ({rate / FOOT:.1f} ft/s)"
    )
    source = descent["source"]
    if source is not None:
        (v_lo, v_hi), (m_lo, m_hi) = source["rates"], source["masses"]
        rates = f"{v_lo / FOOT:.1f}" if v_lo == v_hi else f"{v_lo / FOOT:.1f}-{v_hi / FOOT:.1f}"
        masses = f"{m_lo:.0f} kg" if m_lo == m_hi else f"{m_lo:.0f}-{m_hi:.0f} kg"
        text += (
            f"; preset {source['label']}: {rates} ft/s at {masses} in {source['density']:g} kg/m³"
            f" ({source['citation']})"
        )
        if not descent["inside"]:
            # the test is on the mass that falls as this one does in the source's air, not the mass itself
            equivalent = _equivalent_mass(descent["mass"], descent["density"], source["density"])
            if math.isclose(descent["density"], source["density"], rel_tol=1e-9):
                text += "; this jump's mass is outside the masses the preset is set for"
            else:
                text += (
                    f"; in this air the jump descends as {equivalent:.0f} kg would in {source['density']:g} kg/m³, "
                    "outside the masses the preset is set for"
                )
    warning = descent_warning(descent)
    return text if warning is None else f"{text}\nwarning: {warning}"


def descent_warning(descent: dict[str, Any]) -> str | None:
    """What is wrong with a :func:`canopy_descent` no canopy could have, or None.

    A canopy's steady descent at or above the jumper's steady speed in free
    fall in the same air means a canopy with less drag than the body it
    carries: a lumped drag or a drag area in the wrong units, most often.
    """
    if descent["rate"] < descent["freefall_rate"]:
        return None
    return (
        f"the canopy descends no slower than the jumper falls without it ({descent['rate']:.2f} against "
        f"{descent['freefall_rate']:.2f} m/s in the same air): its drag is below the jumper's own"
    )
