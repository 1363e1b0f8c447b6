"""Runners: a whole jump phase by phase, and the fits and guidance built on the same equations.

:mod:`~paratrooper.run.simulation` runs a jump's phases one after the other
(IMODE 4), each started where the last ended, its events located on the
solution by :mod:`~paratrooper.run.events`; :mod:`~paratrooper.run.fit` and
:mod:`~paratrooper.run.canopy_fit` estimate drag from a real log (IMODE 5),
and :mod:`~paratrooper.run.guide` optimises a gliding canopy's heading to a
target (IMODE 6).
"""
