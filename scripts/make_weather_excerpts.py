"""Cut the small NetCDF excerpts of tests/data from the shared ERA5 files.

Each excerpt is a 3×3 box of grid points, a few times and every level of
one shared file, written in the file's own layout and encoding (the older
CDS file's packed 16-bit integers stay packed with the same scale and
offset, so the values are the file's own; the ``GRIB_*`` attributes cfgrib
wrote on each variable are left out), as NetCDF 3: the newer file is
NetCDF 4 (HDF5), whose overhead alone is 30 kB on a file this small. See
tests/data/README.md.

Run: ``python scripts/make_weather_excerpts.py [SHARED_FOLDER]`` (default
``/work/shared/data/weather``).
"""

from __future__ import annotations

import sys
from pathlib import Path

import xarray as xr

ROOT = Path(__file__).resolve().parent.parent
#: The excerpts: output name, shared file, and the box and times taken (by index).
EXCERPTS = {
    "era5-bella-lui-excerpt.nc": (
        "bella_lui_weather_data_ERA5.nc",
        {"time": [1, 2, 3], "latitude": [5, 6, 7], "longitude": [2, 3, 4]},
    ),
    "era5-euroc-excerpt.nc": (
        "euroc_2022_all_windows.nc",
        {"valid_time": [10, 11], "latitude": [1, 2, 3], "longitude": [1, 2, 3]},
    ),
}
#: Encoding keys that describe the source file rather than how to write a variable.
_SOURCE_KEYS = ("source", "original_shape", "chunksizes", "preferred_chunks", "contiguous", "coordinates")
#: Compression and chunking settings left out: on a few kB they only add HDF5 overhead.
_STORAGE_KEYS = ("zlib", "szip", "zstd", "bzip2", "blosc", "shuffle", "complevel", "fletcher32")


def main(shared: Path) -> None:
    for name, (source, box) in EXCERPTS.items():
        with xr.open_dataset(shared / source) as ds:
            part = ds.isel(box).load()
            for var in part.variables.values():  # cfgrib's record of the GRIB keys: not read, 6 kB a file
                var.attrs = {k: a for k, a in var.attrs.items() if not k.startswith("GRIB_")}
            encoding = {
                v: {k: e for k, e in part[v].encoding.items() if k not in _SOURCE_KEYS + _STORAGE_KEYS}
                for v in part.variables
            }
            part.attrs["history"] = (
                f"excerpt of {source} (ERA5, Copernicus Climate Change Service) by {Path(__file__).name}"
            )
            # NetCDF 3 whatever the source: HDF5's own overhead would be 30 kB on so small a file
            part.to_netcdf(ROOT / "tests" / "data" / name, encoding=encoding, format="NETCDF3_64BIT")
        print(f"wrote tests/data/{name}: {(ROOT / 'tests' / 'data' / name).stat().st_size} bytes")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("/work/shared/data/weather"))
