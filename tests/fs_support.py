"""File-system helpers shared by the tests of the writers and of the output-folder check."""

import os
import re
from contextlib import contextmanager


@contextmanager
def umask(mask: int):
    """Run the block under the process umask ``mask``, then restore the previous one."""
    old = os.umask(mask)
    try:
        yield
    finally:
        os.umask(old)


@contextmanager
def unlinks_seen():
    """Record, at each ``os.unlink`` in the block, ``(folder, sorted names in it)`` before it."""
    seen, real_unlink = [], os.unlink

    def spy(path, *args, **kw):
        folder = os.path.dirname(path)
        seen.append((folder, sorted(os.listdir(folder))))
        return real_unlink(path, *args, **kw)

    os.unlink = spy
    try:
        yield seen
    finally:
        os.unlink = real_unlink


def assert_one_hidden_probe_removed(seen: list, folder) -> None:
    """One write probe, a hidden ``.tmp-*.probe`` alone in ``folder``, and removed again."""
    assert len(seen) == 1
    where, names = seen[0]
    assert where == str(folder)
    assert len(names) == 1 and re.fullmatch(r"\.tmp-[^/]+\.probe", names[0]), names
    assert os.listdir(folder) == []
