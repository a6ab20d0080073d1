"""The command line: ``shaketable-lab simulate | analyze | sweep | tune | reproduce | replay | experiment``.

A thin face over the library: every number comes from the same calls the
book makes.  Bad input prints one line, ``shaketable-lab: error: …``, on
standard error and exits with status 2, and nothing is written.
"""

from __future__ import annotations

import os
import signal
import sys
import threading
import warnings

from shaketable_lab.cli.commands import COMMANDS
from shaketable_lab.cli.parser import _OPTION_OF, _STDOUT, PROG, UsageError, build_parser

__all__ = ["main", "build_parser"]


class _Interrupted(BaseException):
    """SIGTERM (or SIGHUP) arrived: unwind, removing any temporary file, and exit 128 + signal."""

    def __init__(self, signum):
        super().__init__(signum)
        self.signum = signum


def _message(exc: BaseException) -> str:
    """The error as one line, the library's parameter names given as the options that set them."""
    from shaketable_lab._validate import NamedParameterError

    text = exc.render(_OPTION_OF) if isinstance(exc, NamedParameterError) else str(exc)
    return " ".join(text.split()) or type(exc).__name__


_SIGNALS = tuple(getattr(signal, name) for name in ("SIGTERM", "SIGHUP") if hasattr(signal, name))


def _raise_interrupted(signum, frame):
    raise _Interrupted(signum)


class _Quit:
    """SIGTERM/SIGHUP raise :class:`_Interrupted` while the command runs (main thread only)."""

    def __enter__(self):
        self.saved = {}
        if threading.current_thread() is threading.main_thread():
            for sig in _SIGNALS:
                self.saved[sig] = signal.signal(sig, _raise_interrupted)
        return self

    def __exit__(self, *exc):
        for sig, handler in self.saved.items():
            signal.signal(sig, handler)
        return False


def _silence(stream):
    """After a closed pipe or a failed write, point the stream's descriptor at /dev/null."""
    try:
        stream.flush()
    except (OSError, ValueError):
        pass
    try:
        fd = stream.fileno()
    except (OSError, ValueError, AttributeError):
        return
    null = os.open(os.devnull, os.O_WRONLY)
    os.dup2(null, fd)
    os.close(null)


def _run(a, out, err):
    COMMANDS[a.command](a, out, err)


def _usable_stream(stream):
    """``stream``, able to write every character the messages use (·, −, η, µ) or its stand-in.

    A closed standard error (``2>&-``) becomes a sink, so that bad input still exits 2; a
    stream whose encoding lacks a character (``PYTHONIOENCODING=ascii``, a Latin-1 terminal)
    writes ``?`` for it instead of stopping half-way with an encoding error.
    """
    if stream is None:
        import io

        return io.StringIO()
    encoding = getattr(stream, "encoding", None)
    if encoding and hasattr(stream, "reconfigure"):
        try:
            "·−ηµ≈±²".encode(encoding)
        except (UnicodeEncodeError, LookupError):
            try:
                stream.reconfigure(errors="replace")
            except (ValueError, OSError):  # a detached or closed stream: leave it as it is
                pass
    return stream


def _internal_error(exc: BaseException, err) -> int:
    """One line for an exception no check foresaw: it is a bug, and the line says so (exit 1)."""
    err.write(f"{PROG}: error: internal error, a bug in shaketable-lab (please report it with the "
              f"command you ran): {type(exc).__name__}: {_message(exc)}\n")
    return 1


def main(argv=None, out=None, err=None) -> int:
    """Run the command line; returns the exit status.

    0 success; 2 bad input, including a destination that cannot be written
    (checked before anything is computed) and a value too large to compute with, with one line
    on standard error and nothing written; 1 a write that failed on the way (a full disk), one
    line, nothing half-written, or an internal error (a bug: one line naming it, no traceback); 130 (SIGINT, Ctrl-C), 143 (SIGTERM) or
    129 (SIGHUP): one line, the temporary file removed; 141 quietly when
    standard output is a pipe closed early (``… | head -1``), as Unix tools do.
    Warnings (library warnings, and numpy's numerical ones, which the checks
    should make impossible) are printed one line each, after the results.

    Parameters
    ----------
    argv : list of str or None
        Arguments without the program name (default: ``sys.argv[1:]``).
    out, err : file-like or None
        Where results and messages go (default: standard output and error).
    """
    err = _usable_stream(sys.stderr if err is None else err)
    out = sys.stdout if out is None else out
    if out is None:  # started with standard output closed (``>&-``): nowhere to put results
        err.write(f"{PROG}: error: cannot write standard output: it is closed\n")
        return 1
    out = _usable_stream(out)
    _STDOUT[0] = out
    caught = []
    try:
        with _Quit(), warnings.catch_warnings(record=True) as caught:
            a = build_parser().parse_args(argv)
            _run(a, out, err)
            out.flush()
    except (UsageError, ValueError) as exc:
        err.write(f"{PROG}: error: {_message(exc)}\n")
        return 2
    except TypeError as exc:  # the library's wrong-type errors name their parameter; others are bugs
        from shaketable_lab._validate import NamedParameterError

        if not isinstance(exc, NamedParameterError):
            return _internal_error(exc, err)
        err.write(f"{PROG}: error: {_message(exc)}\n")
        return 2
    except SystemExit as exc:  # --help, --version
        return int(exc.code or 0)
    except KeyboardInterrupt:
        err.write(f"{PROG}: interrupted\n")
        return 128 + int(signal.SIGINT)
    except _Interrupted as exc:
        err.write(f"{PROG}: stopped by {signal.Signals(exc.signum).name}\n")
        return 128 + int(exc.signum)
    except BrokenPipeError:
        _silence(out)
        return 128 + int(getattr(signal, "SIGPIPE", 13))
    except OSError as exc:
        where = exc.filename if exc.filename is not None else "standard output"
        if exc.filename is None:
            _silence(out)
        err.write(f"{PROG}: error: cannot write {where}: {exc.strerror or exc}\n")
        return 1
    except (OverflowError, MemoryError) as exc:  # a number or a size beyond what the machine holds
        err.write(f"{PROG}: error: a value is too large for this computation "
                  f"({type(exc).__name__}: {_message(exc)}); give smaller options\n")
        return 2
    except Exception as exc:  # noqa: BLE001 - one line instead of a traceback, said to be a bug
        return _internal_error(exc, err)
    finally:
        _STDOUT[0] = None
    seen = set()
    for w in caught:
        text = " ".join(str(w.message).split())
        if text in seen:
            continue
        seen.add(text)
        kind = "numerical problem: " if issubclass(w.category, RuntimeWarning) else ""
        err.write(f"{PROG}: warning: {kind}{text}\n")
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
