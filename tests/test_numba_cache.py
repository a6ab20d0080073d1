"""The compiled kernel never runs stale code: its cache is stamped by every source it inlines.

numba's own ``cache=True`` stamps a function with its defining file only; the kernel
(``_kernel.py``) inlines the friction laws of ``friction/laws.py``. Here a copy of the package has
its cache warmed, then a law is edited in the copy: the next run must use the edited law
(a viscous term doubled in the law gives what the unedited law gives with b doubled).
"""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent

RUN = """
import sys
import numpy as np
from shaketable_lab import Stribeck, simulate
b = float(sys.argv[1])
r = simulate(friction=Stribeck(2.0, 3.0, 5e-3, b), duration_s=1.0)
print(repr(float(r.friction_force[5000])), repr(float(r.x[-1])))
"""


def _run(package_root: Path, b: float):
    env = dict(os.environ, PYTHONPATH=str(package_root))
    env.pop("NUMBA_CACHE_DIR", None)  # the cache lives in the copy's __pycache__
    out = subprocess.run([sys.executable, "-c", RUN, str(b)], capture_output=True, text=True,
                         env=env, cwd=package_root, timeout=600)
    assert out.returncode == 0, out.stderr[-2000:]
    return tuple(float(v) for v in out.stdout.split())


def test_every_cached_kernel_function_is_stamped_by_the_friction_laws_too():
    from shaketable_lab.friction import laws as friction
    from shaketable_lab.simulation import _kernel

    stamped = [v for v in vars(_kernel).values() if hasattr(v, "_cache") and hasattr(v, "py_func")]
    assert len(stamped) >= 10
    for dispatcher in stamped:
        sources = {Path(s).name for s in dispatcher._cache.sources}
        assert {"_kernel.py", "laws.py"} <= sources, dispatcher.py_func.__name__
    assert Path(friction.__file__).name in {Path(s).name for s in _kernel.SOURCES}


def test_an_edited_law_is_what_a_warm_cache_runs(tmp_path):
    copy = tmp_path / "pkg"
    shutil.copytree(ROOT / "shaketable_lab", copy / "shaketable_lab",
                    ignore=shutil.ignore_patterns("__pycache__"))
    before = _run(copy, 5.0)           # warms the copy's cache
    doubled_b = _run(copy, 10.0)       # the same code with b doubled (same cache entry)
    law = copy / "shaketable_lab" / "friction" / "laws.py"
    text = law.read_text()
    assert text.count("+ viscous_a_s_per_m * velocity_m_s)") == 1
    law.write_text(text.replace("+ viscous_a_s_per_m * velocity_m_s)", "+ 2.0 * viscous_a_s_per_m * velocity_m_s)"))
    after = _run(copy, 5.0)            # the edited law, with the cache warm
    assert not np.allclose(after, before)
    np.testing.assert_allclose(after, doubled_b, rtol=1e-12, atol=1e-15)
