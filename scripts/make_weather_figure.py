"""Regenerate ``figures/weather/kaltbrunn_profile.png``: ERA5 over Kaltbrunn, 13:00 UTC on 22 February 2020.

The profile of the shared ERA5 file ``bella_lui_weather_data_ERA5.nc`` (from
the RocketPy repository) over the Bella Lui rocket's launch site, drawn by
:func:`paratrooper.plotting.weather.plot_profile`, as ``paratrooper weather
FILE --at 47.213 9.003 --time 2020-02-22T13:00Z --figure F`` draws it.

Usage: ``python scripts/make_weather_figure.py [WEATHER_FOLDER]`` (default
``../shared/data/weather`` beside the repository).
"""

from __future__ import annotations

import sys
from pathlib import Path

from paratrooper.plotting.weather import plot_profile
from paratrooper.weather import read_profile

ROOT = Path(__file__).resolve().parent.parent
DEFAULT = ROOT.parent / "shared" / "data" / "weather"


def main(folder: Path) -> None:
    profile = read_profile(folder / "bella_lui_weather_data_ERA5.nc", lat=47.213, lon=9.003, time="2020-02-22T13:00Z")
    target = ROOT / "figures" / "weather" / "kaltbrunn_profile.png"
    target.parent.mkdir(parents=True, exist_ok=True)
    plot_profile(profile)["figure"].savefig(target, dpi=120)
    print(f"wrote {target.relative_to(ROOT)}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else DEFAULT)
