"""Results computed once a run and shared by every pytest-xdist worker of it.

A result some seconds long to compute (a whole jump at 5 Hz takes ten) that
several test modules use would be computed by each worker that runs one of
them. The first worker to ask computes it and leaves it, pickled, in a folder
the run's first process made (its path in :data:`FOLDER_VARIABLE`, inherited by
the workers); the others wait on its lock and read it.
"""

from __future__ import annotations

import fcntl
import hashlib
import os
import pickle
from collections.abc import Callable
from pathlib import Path
from typing import TypeVar

T = TypeVar("T")

#: The environment variable naming the run's folder of shared results.
FOLDER_VARIABLE = "PARATROOPER_TESTS_SHARED"


def computed_once(key: str, compute: Callable[[], T]) -> T:
    """The value of ``compute()``, computed by the first process of the run to ask for `key`.

    Outside a pytest run that made the folder (a test module run by hand),
    it is computed here.
    """
    folder = os.environ.get(FOLDER_VARIABLE)
    if not folder or not Path(folder).is_dir():
        return compute()
    name = hashlib.sha256(key.encode()).hexdigest()[:24]
    path = Path(folder) / f"{name}.pickle"
    with open(Path(folder) / f"{name}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if path.exists():
            with open(path, "rb") as stream:
                return pickle.load(stream)
        value = compute()
        partial = path.with_suffix(".partial")
        with open(partial, "wb") as stream:
            pickle.dump(value, stream)
        partial.replace(path)
        return value
