"""The GEKKO side: the equations of motion, the model of a phase, its grid, settings and local solve.

:mod:`~paratrooper.model.equations` declares the point-mass equations once
for any IMODE (and writes the same right-hand side in numbers for scipy),
:mod:`~paratrooper.model.build` builds the model of one phase from a jump
and a drag law, :mod:`~paratrooper.model.grid` and
:mod:`~paratrooper.model.settings` lay out its time grid and solver
options, and :mod:`~paratrooper.model.solve` solves it locally
(``remote=False``) and removes its folder. :mod:`~paratrooper.model.peak`
integrates an opening's peak load with scipy from the solved start.
"""
