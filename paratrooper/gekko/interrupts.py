"""Stop signals (Ctrl-C, SIGTERM, SIGHUP) that stop a run at once, but never in the middle of a fork.

Nothing here acts on import, and no library call installs anything: the
command line's ``main`` does, and so may a library user, with
:func:`stop_signals`::

    with paratrooper.stop_signals():
        result = paratrooper.simulate(jump)  # a SIGTERM now removes GEKKO's folders and kills apm

Inside the block a stop signal raises ``KeyboardInterrupt`` so that every
``with`` block and ``finally`` clause on the way out removes its GEKKO
folder and kills its ``apm``; on leaving it, the signal handlers are the
ones it found. Python runs a signal handler in the main thread between
any two bytecodes, and two places cannot take an exception there:

- **the fork of a child process.** ``subprocess`` runs the
  ``os.register_at_fork`` handlers of ``logging`` and
  ``concurrent.futures`` around the fork; an exception raised in one of
  them is printed and dropped, so the stop is lost, and a lock taken before
  the fork is never given back: the next fork in another thread waits on it
  for ever. And a stop raised after the fork but before the new ``apm`` is
  known would leave that ``apm`` running.
- **code that catches everything.** GEKKO's bare ``except:`` clauses, and
  imports that turn any failure into ``ImportError``, can swallow the
  ``KeyboardInterrupt`` or turn it into another error.
- **code whose exceptions Python drops.** A ``__del__`` method, a weak
  reference's callback and a garbage collector's callback (Dask's
  ``distributed`` has one) cannot raise: Python prints "Exception ignored
  in ..." with a traceback and goes on. Inside a block, such a dropped stop
  is not printed (:func:`_unraisable`, the block's
  ``sys.unraisablehook``) and its signal is sent again to the main thread,
  which takes it where it is raised.

So :func:`stop_signal`, the handler, defers the stop while the main thread
is inside a fork (:func:`holding`, and fork hooks) and raises it as soon as
the fork is over; and it latches: once a stop has come, :func:`check`
(called before every solve starts) raises again, :func:`requested` tells
the command line that an error which followed was the stop's doing, and
:func:`exit_status` gives its status by the convention, 128 + the signal's
number (130 for SIGINT, 143 for SIGTERM, 129 for SIGHUP).

The fork hooks: ``os.register_at_fork`` cannot be undone. They are
registered the first time :func:`stop_signals` installs (never on import),
and do nothing while no :func:`stop_signals` block is active, so a process
that leaves the block is back to forking as it did.
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys
import threading
import time
from collections.abc import Iterator
from typing import Any

#: The signals that stop a run (Ctrl-C, a kill, a closed terminal or SSH session), by name.
STOP_SIGNAL_NAMES = ("SIGINT", "SIGTERM", "SIGHUP")
#: Their numbers on this platform.
STOP_SIGNALS = frozenset(getattr(signal, name) for name in STOP_SIGNAL_NAMES if hasattr(signal, name))
#: Exit status of a run stopped without a signal (a ``KeyboardInterrupt`` raised by code): SIGINT's.
INTERRUPTED = 128 + int(signal.SIGINT)

_active = 0  # how many stop_signals() blocks are open (in the main thread)
_hooked = False  # whether the fork hooks are registered (once per process, never undone)
_held = 0  # how deep the main thread is inside forks (only it runs signal handlers)
_counted = False  # whether the fork under way was counted in _held (a stop_signals() block was active)
_pending = False  # a stop came while held
_signal: int | None = None  # the first stop signal of this run, None if none came
_last: int | None = None  # the last stop's signal, kept after its block forgot it (last_status)
_once = 0  # how many open stop_signals(once=True) blocks: a stop after the first raised is not raised
_raised = False  # a stop was raised as KeyboardInterrupt since reset (and not dropped by Python)
_passed_on: Any = sys.__unraisablehook__  # the unraisable hook the outermost block found


def stop_signal(signum: int, frame: Any) -> None:
    """The stop signals' handler: raise ``KeyboardInterrupt``, or at the end of the fork under way."""
    global _pending, _signal, _last, _raised
    if _signal is None:
        _signal = signum
    _last = _signal
    if _once and _raised:
        return  # latched already: the run's clean-up after its first stop goes to its end
    if _held:
        _pending = True
        return
    _pending = False  # raised now, not again after a later fork
    _raised = True
    raise KeyboardInterrupt


def requested() -> bool:
    """Whether a stop signal has come since :func:`reset` (or since the outermost :func:`stop_signals` began)."""
    return _signal is not None


def exit_status() -> int:
    """The exit status of a stopped run: 128 + the number of the first stop signal (130 if none came)."""
    return INTERRUPTED if _signal is None else 128 + int(_signal)


def last_status() -> int:
    """:func:`exit_status` of the last stop of the last :func:`stop_signals` block, after the block has forgotten it.

    A stop that comes while the block ends (its handlers being put back)
    leaves the block before it can say which signal came: SIGTERM there was
    given SIGINT's 130.
    """
    return INTERRUPTED if _last is None else 128 + int(_last)


def reset() -> None:
    """Forget a stop (a command-line run may be one of many in a process)."""
    global _pending, _signal, _raised
    _pending = False
    _signal = None
    _raised = False


def check() -> None:
    """Raise ``KeyboardInterrupt`` if a stop has come: a stop that something swallowed starts no more solves."""
    if _signal is not None:
        raise KeyboardInterrupt


def _main() -> bool:
    return threading.current_thread() is threading.main_thread()


@contextlib.contextmanager
def holding() -> Iterator[None]:
    """Defer a stop that comes in this block (the main thread only) to its end."""
    global _held, _pending, _raised
    main = _main()
    if main:
        _held += 1
    try:
        yield
    finally:
        if main:
            _held -= 1
    if main and not _held and _pending:
        _pending = False
        _raised = True
        raise KeyboardInterrupt


def _set(handler: Any) -> dict[int, Any]:
    """Make `handler` the handler of every stop signal not ignored; returns the handlers it found.

    A signal ignored on entry stays ignored, as the convention asks: ``nohup``
    ignores SIGHUP, a shell ignores SIGINT in a background job of a script.
    """
    before = {number: signal.getsignal(number) for number in STOP_SIGNALS}
    for number, found in before.items():
        if found is not signal.SIG_IGN:
            signal.signal(number, handler)
    return before


@contextlib.contextmanager
def stop_signals(*, once: bool = False) -> Iterator[None]:
    """Within the block, SIGINT, SIGTERM and SIGHUP stop the run as Ctrl-C does; on leaving, all is as it was.

    A stop raises ``KeyboardInterrupt`` in the main thread (deferred to the
    end of a fork under way); a signal ignored on entry (``nohup``'s SIGHUP)
    stays ignored, so that every GEKKO session on the way out
    removes its folder and kills its ``apm``. The signal handlers found on
    entry are put back on exit, and a stop is forgotten when the outermost
    block ends. Outside the main thread (where Python cannot set signal
    handlers) the block does nothing.

    The first block of a process registers fork hooks
    (``os.register_at_fork``, which cannot be undone) that do nothing
    outside a block.

    Parameters
    ----------
    once : bool
        Raise only the first stop: those after it are latched (:func:`check`
        still raises) but not raised, so that what the first one set going
        (a stopped dispersion writing the samples it has) is not cut short.
        A third Ctrl-C in quick succession came after the clean-up's held
        block and before the command line ignored the signals, and the
        samples taken were never written.
    """
    global _active, _last, _passed_on, _once
    if not _main():
        yield
        return
    if not _active:
        reset()
        _last = None
    unraisable = sys.unraisablehook
    if unraisable is not _unraisable:  # the outermost block's: an inner one finds the outer one's
        _passed_on = unraisable
    sys.unraisablehook = _unraisable  # before the handlers: a stop they raise may land where it is dropped
    before = _set(stop_signal)  # first: a stop from here on is raised, and the handlers put back
    _active += 1
    _once += once
    try:
        _register_fork_hooks()
        yield
    finally:
        _once -= once
        _active -= 1
        for number, handler in before.items():
            signal.signal(number, handler)
        sys.unraisablehook = unraisable  # last: a stop dropped until the handlers are back is not printed
        if not _active:
            reset()


def _unraisable(unraisable: Any) -> None:
    """A :func:`stop_signals` block's ``sys.unraisablehook``: a stop that Python dropped is sent again, unprinted.

    Every other exception dropped goes to the hook found on entry.
    """
    global _held, _raised
    if not (issubclass(unraisable.exc_type, KeyboardInterrupt) and requested() and _main()):
        _passed_on(unraisable)
        return
    _raised = False  # dropped: the stop sent again is raised, once=True or not
    # Held meanwhile, as in a fork: a stop raised in this hook would be dropped and printed too. Sent again
    # by another thread once the main thread is out of here.
    _held += 1
    try:
        threading.Thread(target=_interrupt_when_out, daemon=True).start()
    finally:
        _held -= 1


def ignore_stop_signals() -> None:
    """Ignore the stop signals (main thread only): a second Ctrl-C must not interrupt a stopped run's clean-up.

    Meant inside a :func:`stop_signals` block, whose end restores the handlers.
    """
    if _main():
        _set(signal.SIG_IGN)


def _fork_begins() -> None:
    global _held, _counted
    _counted = bool(_active) and _main()
    if _counted:
        _held += 1


def _fork_ends() -> None:
    global _held, _pending, _counted
    if not (_counted and _main()):
        return
    _counted = False
    if _held == 1 and _pending:
        # Not raised here: an exception in a fork handler is dropped, and a signal handler would run
        # at once, still inside the fork. Another thread raises it once the main thread is out (and
        # again, if it falls into another fork). A stop that comes while it starts is only pending.
        _pending = False
        threading.Thread(target=_interrupt_when_out, daemon=True).start()
    _held -= 1  # last: from here on a stop is raised outside the fork


def _interrupt_when_out() -> None:
    while _held:
        time.sleep(0.001)
    # The stop's own signal again, to the main thread, which also wakes it from a blocking call (a
    # wait, a sleep); its handler is stop_signal, since it came there (another signal may be ignored).
    main = threading.main_thread().ident
    if main is not None and _active:
        signal.pthread_kill(main, signal.SIGINT if _signal is None else _signal)


def _forked() -> None:
    # a child that goes on running Python (a process pool's worker) starts outside any fork
    global _held, _pending, _counted
    _held = 0
    _pending = _counted = False


def _register_fork_hooks() -> None:
    """Register the fork hooks, once per process, after logging's and concurrent.futures' own.

    Fork handlers run "before" in the reverse order of registration and
    "after" in the order, so ours come first and last.
    """
    global _hooked
    if _hooked or not hasattr(os, "register_at_fork"):
        return
    import concurrent.futures.thread  # noqa: F401  (their fork handlers are registered before ours)
    import logging  # noqa: F401

    os.register_at_fork(before=_fork_begins, after_in_parent=_fork_ends, after_in_child=_forked)
    _hooked = True
