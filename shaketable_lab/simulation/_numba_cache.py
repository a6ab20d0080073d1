"""numba's on-disk cache, keyed on every source a compiled function inlines.

``@njit(cache=True)`` stamps a cached machine-code function with the hash of the file the
Python function is defined in, and nothing else. The simulator's kernel (``_kernel.py``)
compiles and inlines the friction laws of ``friction/laws.py``: with numba's stamp, an edit to a
law leaves the old law running from the cache. :func:`jit` compiles like ``njit`` and gives
the function a cache whose freshness stamp is the hash of *every* file in ``sources``, so an
edit to any of them recompiles.

This uses numba's cache classes (``numba.core.caching``: ``FunctionCache``, the locators),
which have kept their shape since numba 0.49. If they are ever missing, :func:`jit` compiles
without an on-disk cache — slower to start, never stale.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

from numba import njit

__all__ = ["jit", "sources_stamp"]


def sources_stamp(sources) -> tuple:
    """The freshness stamp of a cached function: (file name, SHA-256 of its bytes) per source."""
    out = []
    for path in sources:
        data = Path(path).read_bytes()
        out.append((os.path.basename(path), hashlib.sha256(data).hexdigest()))
    return tuple(out)


def _cache_class(sources):
    try:
        from numba.core import caching
        locators = [caching.UserProvidedCacheLocator, caching.InTreeCacheLocator,
                    caching.UserWideCacheLocator]
        base_impl, base_cache = caching.CompileResultCacheImpl, caching.FunctionCache
    except (ImportError, AttributeError):
        return None
    sources = tuple(str(Path(s).resolve()) for s in sources)

    def stamped(locator):
        return type("Sources" + locator.__name__, (locator,),
                    {"get_source_stamp": lambda self: sources_stamp(sources)})

    impl = type("SourcesCacheImpl", (base_impl,), {"_locator_classes": [stamped(c) for c in locators]})
    return type("SourcesFunctionCache", (base_cache,), {"_impl_class": impl, "sources": sources})


def jit(sources, **options):
    """``numba.njit(**options)`` with an on-disk cache stamped by every file of ``sources``.

    Parameters
    ----------
    sources : sequence of path
        Every Python file whose code the function compiles (its own file included).
    **options
        Passed to ``numba.njit`` (``cache`` is set here).
    """
    cache = _cache_class(sources)

    def wrap(func):
        dispatcher = njit(cache=False, **options)(func)
        if cache is not None:
            dispatcher._cache = cache(dispatcher.py_func)
        return dispatcher

    return wrap
