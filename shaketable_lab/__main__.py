"""``python -m shaketable_lab`` and the ``shaketable-lab`` console script run the command line.

Both enter through :func:`_entry` (the console script is
``shaketable_lab.__main__:_entry``), and ``import shaketable_lab`` loads
nothing heavy (its names are imported on first use), so this module's
handling is in place within microseconds of the interpreter's start.
A signal that arrives while the command line is still being imported gets
the same one line and exit status as one during the run (130 for SIGINT,
143 for SIGTERM, 129 for SIGHUP), not a traceback or a silent death: the
SIGTERM/SIGHUP handler is installed here, before ``cli`` and what it imports
are loaded (:func:`shaketable_lab.cli.main` installs its own for the run and
restores this one afterwards).  A signal that the parent set to be ignored
stays ignored.
"""

import signal
import sys

_PROG = "shaketable-lab"


class _Stopped(BaseException):
    def __init__(self, signum):
        super().__init__(signum)
        self.signum = signum


def _stop(signum, frame):
    raise _Stopped(signum)


def _install() -> None:
    for name in ("SIGTERM", "SIGHUP"):
        sig = getattr(signal, name, None)
        if sig is not None and signal.getsignal(sig) is signal.SIG_DFL:
            signal.signal(sig, _stop)


def _entry() -> int:
    try:
        _install()
        from shaketable_lab.cli import main

        return main()
    except KeyboardInterrupt:
        sys.stderr.write(f"{_PROG}: interrupted\n")
        return 128 + int(signal.SIGINT)
    except _Stopped as exc:
        sys.stderr.write(f"{_PROG}: stopped by {signal.Signals(exc.signum).name}\n")
        return 128 + exc.signum


if __name__ == "__main__":
    sys.exit(_entry())
