"""The profiles of the shared ERA5 files against xarray's own interpolation, at random points and times.

For each file, `--points` points drawn uniformly inside its grid and times
between two of its times a regular step apart (seeded; none in a hole of
its times, which the reader refuses): :func:`paratrooper.weather.read_profile` against
``xarray.Dataset.interp`` (scipy's linear interpolation in time, latitude
and longitude at once, on every pressure level), with the altitude
``h = r₀·H/(r₀ − H)``, ``H = z/g₀``, and the density ``p/(R·T)`` written
here. Prints the largest difference of each quantity over all levels and
points, against the tests' tolerances (``tests/test_weather.py``: altitude
1e-6 m, wind 1e-9 m/s, temperature 1e-9 K, density 1e-12 relative), which
leave four orders of magnitude above the rounding these differences are.

Usage: ``python scripts/verify_weather.py [WEATHER_FOLDER] [--points N] [--seed S]``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import xarray as xr

from paratrooper.weather import read_profile

ROOT = Path(__file__).resolve().parent.parent
DEFAULT = ROOT.parent / "shared" / "data" / "weather"
FILES = ("bella_lui_weather_data_ERA5.nc", "euroc_2022_all_windows.nc")
G0, R0, R_AIR = 9.80665, 6356766.0, 287.05287


def reference(ds: xr.Dataset, lat: float, lon: float, when: np.datetime64) -> dict[str, np.ndarray]:
    tname = "valid_time" if "valid_time" in ds.dims else "time"
    lname = "pressure_level" if "pressure_level" in ds.dims else "level"
    at = ds[["z", "t", "u", "v"]].interp({tname: when, "latitude": lat, "longitude": lon}, method="linear")
    pressure = ds[lname].values.astype(float) * 100.0
    height = at.z.values / G0
    altitude = R0 * height / (R0 - height)
    order = np.argsort(altitude)
    return {
        "altitude": altitude[order],
        "wind_north": at.v.values[order],
        "wind_east": at.u.values[order],
        "temperature": at.t.values[order],
        "density": (pressure / (R_AIR * at.t.values))[order],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folder", nargs="?", type=Path, default=DEFAULT)
    parser.add_argument("--points", type=int, default=50)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    print(f"{'file':34s} {'levels':>6s} {'altitude [m]':>13s} {'wind [m/s]':>11s} {'T [K]':>9s} {'density':>9s}")
    for name in FILES:
        path = args.folder / name
        with xr.open_dataset(path) as ds:
            ds = ds.load()
            tname = "valid_time" if "valid_time" in ds.dims else "time"
            times = ds[tname].values.astype("datetime64[s]").astype(np.int64)
            steps = np.diff(times)
            regular = np.flatnonzero(steps == steps.min())
            worst = dict.fromkeys(("altitude", "wind", "temperature", "density"), 0.0)
            levels = 0
            for _ in range(args.points):
                lat = rng.uniform(float(ds.latitude.min()), float(ds.latitude.max()))
                lon = rng.uniform(float(ds.longitude.min()), float(ds.longitude.max()))
                # between two times a regular step apart: a file of daytime windows (euroc) has holes overnight,
                # where the reader refuses a time, rightly
                i = int(rng.choice(regular))
                when = np.datetime64(int(rng.uniform(times[i], times[i + 1])), "s")
                p = read_profile(path, lat=lat, lon=lon, time=str(when) + "Z")
                ref = reference(ds, lat, lon, when.astype("datetime64[ns]"))
                levels += len(p.altitude)
                worst["altitude"] = max(worst["altitude"], np.max(np.abs(np.asarray(p.altitude) - ref["altitude"])))
                for key in ("wind_north", "wind_east"):
                    worst["wind"] = max(worst["wind"], np.max(np.abs(np.asarray(getattr(p, key)) - ref[key])))
                worst["temperature"] = max(
                    worst["temperature"], np.max(np.abs(np.asarray(p.temperature) - ref["temperature"]))
                )
                worst["density"] = max(worst["density"], np.max(np.abs(np.asarray(p.density) / ref["density"] - 1)))
        print(
            f"{name:34s} {levels:6d} {worst['altitude']:13.2e} {worst['wind']:11.2e} "
            f"{worst['temperature']:9.2e} {worst['density']:9.2e}"
        )
    print(
        "tolerances (tests/test_weather.py): altitude 1e-6 m, wind 1e-9 m/s, temperature 1e-9 K, density 1e-12 (relative)"
    )


if __name__ == "__main__":
    main()
