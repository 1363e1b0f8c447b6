"""Map outputs shared by the subcommands: what they need installed, and the GeoJSON, KML and JSON they write.

``plan``, ``simulate``, ``dispersion`` and ``guide`` put their results on the
map the same way: a local frame (:class:`paratrooper.io.geo.TrackFrame`)
turns their metres into latitudes and longitudes, and these helpers check
the outputs before any work and write them after it.
"""

from __future__ import annotations

import argparse
from typing import Any

from paratrooper.errors import ParameterError

#: What each map output needs installed (module, package to install).
NEEDS = {
    "kml": [("simplekml", "simplekml")],
    "map": [("folium", "folium")],
}


def check_installed(args: argparse.Namespace) -> None:
    """Refuse a map output whose library is missing, before any work, naming the option and the package."""
    import importlib.util

    for option, needs in NEEDS.items():
        if getattr(args, option, None) is None:
            continue
        for module, package in needs:
            if importlib.util.find_spec(module) is None:
                raise ParameterError(
                    f"--{option}", f"needs the {package} package: pip install {package} (or paratrooper[maps])"
                )


def with_geographic(text: str, frame: Any, points: dict[str, tuple[float, float] | None], origin: str = "exit") -> str:
    """A JSON document (`text`) with a ``geographic`` block: the frame and the latitude/longitude of local points.

    `points` maps a name to a local point ``(x, z)`` [m] (or None), as in the
    document; the frame's origin is the block's `origin` entry.
    """
    import json

    from paratrooper.io.files import json_text

    data = json.loads(text)
    block: dict[str, Any] = {origin: frame.origin.to_dict(), "heading": frame.heading}
    for name, point in points.items():
        block[name] = None if point is None else frame.point(*point).to_dict()
    data["geographic"] = block
    return json_text(data)


def write_text(path: Any, text: str) -> None:
    """Write `text` and a newline to an output path or checked target (atomically for a regular file)."""
    from paratrooper.io.files import write_output

    write_output(path, lambda f: f.write(text + "\n"))


def write_geo(
    features: list[Any],
    args: argparse.Namespace,
    targets: dict[str, Any],
    name: str,
    stream: Any = None,
    title: str = "",
) -> None:
    """Write `features` to the ``--geojson``, ``--kml`` and ``--map`` files given, each announced on `stream`.

    `targets` are the outputs checked before the work
    (:func:`~paratrooper.cli.options.check_output_paths`), by option: they
    are written as they are, not checked again, and announced by the name
    the user gave in `args`. `name` names the KML document, `title` the map
    (`name` if empty); `stream` is the standard output unless given.
    """
    from paratrooper.cli.options import announce
    from paratrooper.io.geo import write_geojson, write_kml

    if args.geojson is not None:
        write_geojson(features, targets["--geojson"])
        announce(args.geojson, stream)
    if args.kml is not None:
        write_kml(features, targets["--kml"], name)
        announce(args.kml, stream)
    if getattr(args, "map", None) is not None:
        from paratrooper.plotting.maps import write_map

        write_map(features, targets["--map"], title or name)
        announce(args.map, stream)


#: Farthest ``--target-at`` from the frame's origin [m]: far beyond any
#: canopy's glide (15 km up at a glide ratio of 10 with a 50-m/s wind is under
#: 200 km), where the flat local frame still stands for the ground.
MAX_TARGET_DISTANCE = 1.0e6


def add_target_at(group: Any, origin: str) -> None:
    """The ``--target-at LAT LON`` option, beside ``--target X Z``; `origin` is the option placing the frame."""
    from paratrooper.cli.options import number_option

    group.add_argument(
        "--target-at",
        type=number_option,
        nargs=2,
        metavar=("LAT", "LON"),
        help=f"the target [degrees], instead of --target (needs {origin})",
    )


def check_one_target(args: argparse.Namespace) -> None:
    """Refuse ``--target`` with ``--target-at``.

    ``--target X Z`` is a local point in metres in ``dispersion`` and
    ``guide``, ``--target-at LAT LON`` its latitude and longitude (and
    ``plan``'s target).
    """
    if getattr(args, "target_at", None) is not None and getattr(args, "target", None) is not None:
        raise ParameterError("--target-at", "give either --target X Z (local metres) or --target-at LAT LON, not both")


def check_target_at(args: argparse.Namespace, origin: Any, what: str) -> None:
    """Refuse a ``--target-at`` off the map or farther than :data:`MAX_TARGET_DISTANCE` from `origin`.

    `origin` is the frame's origin (:class:`~paratrooper.io.geo.GeoPoint`),
    `what` names it in the message. :func:`check_one_target` comes first.
    """
    if getattr(args, "target_at", None) is None:
        return
    from paratrooper.io.geo import check_latitude, check_longitude, inverse

    lat = check_latitude("--target-at latitude", args.target_at[0])
    lon = check_longitude("--target-at longitude", args.target_at[1])
    distance = float(inverse(origin, lat, lon)[0])  # Karney's solution holds to the antipode
    if distance > MAX_TARGET_DISTANCE:
        raise ParameterError(
            "--target-at", f"is {distance / 1000:.0f} km from {what}; at most {MAX_TARGET_DISTANCE / 1000:g} km"
        )


def local_target(args: argparse.Namespace, frame: Any) -> tuple[float, float] | None:
    """The target in local metres: ``--target X Z``, or ``--target-at`` placed in `frame` (checked by :func:`check_target_at`)."""
    if getattr(args, "target_at", None) is not None:
        x, z = frame.from_geodetic(args.target_at[0], args.target_at[1])
        return float(x), float(z)
    return None if args.target is None else (float(args.target[0]), float(args.target[1]))
