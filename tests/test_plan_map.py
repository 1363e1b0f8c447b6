"""The HTML map in a real headless browser (Debian's chromium), with the network cut off."""

import json
import re
import shutil
import subprocess

import numpy as np
import pytest

from paratrooper.io.geo import STYLE, GeoPoint, TrackFrame, ellipse_points, feature
from paratrooper.plotting.maps import write_map

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
pytestmark = pytest.mark.skipif(
    CHROMIUM is None, reason="needs Debian's chromium (apt-get install -y chromium) to load the map"
)

#: Collects script errors and counts Leaflet's drawn shapes once the page has loaded.
PROBE = """<script>
window.__errors = [];
window.addEventListener('error', function (e) { window.__errors.push(String(e.message)); });
window.addEventListener('load', function () { setTimeout(function () {
  document.body.setAttribute('data-errors', JSON.stringify(window.__errors));
  document.body.setAttribute('data-shapes', document.querySelectorAll('path.leaflet-interactive').length);
}, 300); });
</script>"""


def browse(page, *extra):
    """Run headless chromium on `page` with no network (every host name fails to resolve)."""
    args = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--host-resolver-rules=MAP * ~NOTFOUND"]
    args += ["--virtual-time-budget=5000", *extra, page.as_uri()]
    return subprocess.run(args, capture_output=True, text=True, timeout=120)


def loaded(html, folder):
    """The page loaded offline with the error collector: (script errors, Leaflet shapes drawn, the DOM)."""
    probed = folder / "probed.html"
    probed.write_text(html.replace("<head>", "<head>" + PROBE, 1))
    proc = browse(probed, "--dump-dom")
    assert proc.returncode == 0, proc.stderr[-2000:]
    body = re.search(r"<body[^>]*>", proc.stdout).group(0)
    errors = json.loads(re.search(r'data-errors="([^"]*)"', body).group(1).replace("&quot;", '"'))
    shapes = int(re.search(r'data-shapes="(\d+)"', body).group(1))
    return errors, shapes, proc.stdout


def every_kind():
    """One feature of every kind a plan draws, around a target at 45°N 7°E (no simulation needed)."""
    target = GeoPoint(45.0, 7.0)
    frame = TrackFrame(target, 30.0)
    track = frame.to_geodetic(np.linspace(-3000, 1000, 5), np.zeros(5))
    ring = ellipse_points((0.0, 0.0), np.array([[4e4, 1e4], [1e4, 2e4]]), 2.0)
    return [
        feature("track", "LineString", *track, "aircraft track"),
        feature("green_light", "LineString", *frame.to_geodetic([-1300, -1100], [0, 0]), "green light"),
        feature("carp", "Point", *frame.to_geodetic(-1200, 0), "CARP", distance=1200.0, bearing=210.0),
        feature("target", "Point", [45.0], [7.0], "target"),
        feature("drop_zone", "Polygon", *frame.to_geodetic([-300, 300, 300, -300], [-300, -300, 300, 300]), "dz"),
        feature("exit", "Point", *frame.to_geodetic(-1250, 0), "exit 1", t=0.0),
        feature("landing", "Point", *frame.to_geodetic(-50, 10), "landing 1", probability=0.9),
        feature("ellipse", "Polygon", *frame.to_geodetic(ring[:, 0], ring[:, 1]), "2-sigma", sigma=2),
        feature("wind", "LineString", *frame.to_geodetic([-200, 0], [100, 0]), "mean wind", speed=3.6),
    ]


def test_map_loads_offline_without_errors_and_draws_every_layer(tmp_path):
    features = every_kind()
    page = tmp_path / "map.html"
    write_map(features, page, "test")
    html = page.read_text()
    assert not re.search(r"<script[^>]+src=|<link[^>]+href=", html)  # Leaflet is in the page
    errors, shapes, dom = loaded(html, tmp_path)
    assert errors == []
    assert shapes == len(features) + 1  # every feature is one shape, and the wind arrow has a head
    for f in features:
        assert STYLE[f.kind].title in dom  # each layer is listed in the layer control
