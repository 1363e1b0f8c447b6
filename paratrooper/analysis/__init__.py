"""Many jumps and logged jumps: uncertainty, dispersion, footprint, drop planning and the phases of a log.

:mod:`~paratrooper.analysis.uncertainty` holds the distributions of uncertain
inputs, :mod:`~paratrooper.analysis.dispersion` runs a seeded Monte Carlo of
whole jumps over them and :mod:`~paratrooper.analysis.footprint` reduces the
landings to a mean point, ellipses and CEPs; :mod:`~paratrooper.analysis.plan`
plans a drop (release point, stick, drop-zone probabilities with Wilson's
interval) on top of them, and :mod:`~paratrooper.analysis.phases` finds the
exit, opening and landing in a real log. Nothing here builds a GEKKO model
itself: the jumps are run by :func:`paratrooper.simulate`.
"""
