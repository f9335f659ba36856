"""SIGINT and SIGTERM during a simulation: stop between steps, never inside a
file write, then hand the signal on.

While ``simulate`` runs (``interruptible``), both signals raise
``SimulationInterrupted`` at the next Python instruction -- a
``KeyboardInterrupt``, so that nothing catching ``Exception`` on the way
swallows it.  Inside a ``file_write`` section (a checkpoint or an output file
being written) the signal is held instead and raised as soon as the section
ends, so the file is finished and moved into place first.  The interrupted
segment is discarded: the checkpoint on disk stays the last segment
boundary, from which a rerun with the same arguments continues to the same
numbers as an uninterrupted run.

Once the run has unwound and the previous handlers are back, ``hand_on``
delivers the signal again, to them: the caller gets exactly what it would
have got without our handler (a ``KeyboardInterrupt`` from Python's default
SIGINT handler; termination by SIGTERM; the scene runner's own SIGTERM
handler), only later and with whole files.  This is the usual discipline of
a program that cleans up on a signal and then dies of it, so that a shell or
a batch system sees the real cause (exit status 128 + signal).

The handlers are installed only in the main thread (the only one Python
delivers signals to) and only over handlers set from Python that are not
"ignore" (``nohup``, background jobs without job control keep ignoring
SIGINT); the previous ones are restored when the run ends, however it ends.
"""
from __future__ import annotations

import contextlib
import signal
import sys
import threading

SIGNALS = ("SIGINT", "SIGTERM")


class SimulationInterrupted(KeyboardInterrupt):
    """``simulate`` stopped by SIGINT or SIGTERM.

    ``signum`` is the signal, ``checkpoint`` the checkpoint file a rerun
    resumes from (None without ``out`` or before the first one) and
    ``t_checkpoint`` its time.  ``simulate`` raises it only when the
    caller's own handler of the signal, to which it is handed on, returns."""

    def __init__(self, message: str = "", signum: int | None = None, checkpoint: str | None = None,
                 t_checkpoint: float | None = None):
        super().__init__(message)
        self.signum, self.checkpoint, self.t_checkpoint = signum, checkpoint, t_checkpoint

    def __reduce__(self):           # picklable with its attributes (process-pool executors)
        return type(self), (str(self), self.signum, self.checkpoint, self.t_checkpoint)


class _State:
    active = False        # our handlers are installed
    depth = 0             # nesting of file_write sections
    pending = None        # a signal held inside a file_write section


_state = _State()


def signal_name(signum) -> str:
    try:
        return signal.Signals(signum).name
    except (TypeError, ValueError):
        return f"signal {signum}"


def _raise(signum):
    raise SimulationInterrupted(f"interrupted by {signal_name(signum)}", signum)


def _handler(signum, frame):
    if _state.depth > 0:
        if _state.pending is None:
            _state.pending = signum
        return
    _raise(signum)


@contextlib.contextmanager
def interruptible():
    """Within the block SIGINT and SIGTERM raise ``SimulationInterrupted``
    (held during ``file_write`` sections); a no-op outside the main thread
    and when already active."""
    if _state.active or threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {}
    try:
        for name in SIGNALS:
            sig = getattr(signal, name, None)
            if sig is None:
                continue
            old = signal.getsignal(sig)
            if old is signal.SIG_IGN or old is None:     # ignored, or a handler not set from Python
                continue
            signal.signal(sig, _handler)
            previous[sig] = old
        _state.active = True
        yield
    finally:
        _state.active = False
        for sig, old in previous.items():
            signal.signal(sig, old)
        _state.pending = None


@contextlib.contextmanager
def file_write():
    """A section a signal does not cut short: a SIGINT or SIGTERM arriving
    inside is raised when the (outermost) section ends."""
    _state.depth += 1
    try:
        yield
    finally:
        _state.depth -= 1
        if _state.depth == 0 and _state.pending is not None:
            signum, _state.pending = _state.pending, None
            _raise(signum)


def hand_on(signum) -> None:
    """Deliver ``signum`` again, now to the handler that ``interruptible``
    restored: its exception propagates from here; with the default action
    (SIGTERM) the process ends by the signal, after the standard streams are
    flushed.  Returns if that handler does."""
    if signum is None:
        return
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (AttributeError, OSError, ValueError):
            pass
    signal.raise_signal(signum)
