"""Files in and out: scenarios (TOML), results (CSV and strict JSON), logs, maps, and safe writes.

:mod:`~paratrooper.io.scenario` reads and writes a jump as TOML,
:mod:`~paratrooper.io.results` holds a simulation's frozen result and its
CSV and JSON, :mod:`~paratrooper.io.tracks` reads FlySight, SENSOR and GPX
logs, :mod:`~paratrooper.io.geo` turns local points into latitude and
longitude, GeoJSON and KML, and :mod:`~paratrooper.io.files` holds what every
writer shares: the output checks, the atomic write, the one strict-JSON
writer (:func:`~paratrooper.io.files.json_text`) and the bounded read of a
text file.
"""
