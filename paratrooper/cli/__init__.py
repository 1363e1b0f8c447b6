"""The command line: ``paratrooper simulate | dispersion | plan | track | fit | guide | size``.

:func:`main` is the console script's entry point; this package and
:mod:`paratrooper.cli.main` import nothing heavy, so that :func:`main`
installs the stop signals before the library is imported.
"""

from paratrooper.cli.main import main

__all__ = ["main"]
