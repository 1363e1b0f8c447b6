"""Read-only records: what a frozen result holds made read-only too.

A frozen dataclass refuses ``result.t = ...`` but not ``result.t[0] = ...``
nor ``result.states["y"] = ...``; a notebook user who edits a result's array
by mistake would see the edit in every later export, statistic and plot of
it. :func:`freeze` makes a record's arrays read-only views and its mappings
:class:`FrozenDict`, once, in the record's ``__post_init__``; the caller's own
arrays are left writable.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any, NoReturn

import numpy as np


class FrozenDict(dict[Any, Any]):
    """A dict that refuses to be changed; it pickles and compares as a dict."""

    def _refuse(self, *args: Any, **kwargs: Any) -> NoReturn:
        raise TypeError("a result's mapping is read-only: make a copy with dict(...) to change it")

    __setitem__ = __delitem__ = clear = pop = popitem = setdefault = update = _refuse
    __ior__ = _refuse

    def __reduce__(self) -> tuple[Any, ...]:
        return (FrozenDict, (dict(self),))


def read_only(value: Any) -> Any:
    """`value` read-only: an array as a read-only view, a mapping or tuple with its members read-only too."""
    if isinstance(value, np.ndarray):
        if not value.flags.writeable:
            return value
        view = value.view()
        view.flags.writeable = False
        return view
    if isinstance(value, Mapping):  # a FrozenDict too: unpickled, its arrays come back writable
        return FrozenDict({k: read_only(v) for k, v in value.items()})
    if type(value) is tuple:  # a named tuple keeps its own type
        return tuple(read_only(v) for v in value)
    return value


class ReadOnly:
    """A frozen dataclass's base whose fields are made read-only when it is made, and when it is unpickled or copied.

    Unpickling and :func:`copy.deepcopy` do not call ``__post_init__``: a
    result saved and loaded again (pickle, joblib, a process pool's or
    Dask's transfer) came back writable.
    """

    def __post_init__(self) -> None:
        freeze(self)

    def __setstate__(self, state: dict[str, Any]) -> None:
        for name, value in state.items():
            object.__setattr__(self, name, value)
        freeze(self)


def freeze(record: Any) -> None:
    """Make the fields of the frozen dataclass `record` read-only in place (:func:`read_only`)."""
    for f in dataclasses.fields(record):
        object.__setattr__(record, f.name, read_only(getattr(record, f.name)))
