"""Run a command as another processor would compute: numba's generic target, numpy's baseline SIMD.

The suite's round-off bounds must hold on any IEEE-754 double machine (with or without FMA, any SIMD
width, any BLAS kernel).  This runs a command (the numerical tests, in CI) with

- ``NUMBA_CPU_NAME=generic``: numba compiles for the x86-64/aarch64 baseline, no FMA contraction, no
  AVX, in a cache folder of its own (``SARSTEREO_NUMBA_CACHE_DIR``, default ``build/numba-cache-generic``)
  so the host's kernels and the generic ones never mix;
- ``NPY_DISABLE_CPU_FEATURES``: every SIMD extension numpy dispatches to on this machine beyond its
  compiled baseline (read from numpy's own ``__cpu_features__``, ``__cpu_baseline__`` and
  ``__cpu_dispatch__``), so its ufuncs (exp, log, sin, sums, ...) take the baseline loops.

OpenBLAS's kernel is left to OpenBLAS: ``OPENBLAS_CORETYPE``/``OPENBLAS_L2_SIZE`` are set on some machines
because older OpenBLAS builds compute wrong results there, and are never changed here.

    python tools/another_processor.py [--show] [--] COMMAND [ARG ...]
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def numpy_features_beyond_baseline() -> list[str]:
    """The SIMD features numpy would dispatch to on this machine that its baseline lacks, in numpy's order."""
    try:
        from numpy._core import _multiarray_umath as umath  # numpy >= 2
    except ImportError:
        from numpy.core import _multiarray_umath as umath  # numpy 1.x
    have = umath.__cpu_features__
    baseline = set(umath.__cpu_baseline__)
    dispatch = list(umath.__cpu_dispatch__)
    return [name for name in dispatch if have.get(name) and name not in baseline]


def environment(base: dict[str, str] | None = None) -> dict[str, str]:
    """``base`` (default ``os.environ``) with the generic-processor settings added."""
    env = dict(os.environ if base is None else base)
    env["NUMBA_CPU_NAME"] = "generic"
    env.pop("NUMBA_CPU_FEATURES", None)  # numba then takes none beyond the generic target's
    env["SARSTEREO_NUMBA_CACHE_DIR"] = env.get("SARSTEREO_GENERIC_NUMBA_CACHE_DIR",
                                               str(REPO / "build" / "numba-cache-generic"))
    env["NPY_DISABLE_CPU_FEATURES"] = " ".join(numpy_features_beyond_baseline())
    return env


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--show", action="store_true", help="print the settings before running")
    parser.add_argument("command", nargs=argparse.REMAINDER, help="the command to run")
    args = parser.parse_args(argv)
    command = args.command[1:] if args.command[:1] == ["--"] else args.command
    env = environment()
    if args.show or not command:
        for key in ("NUMBA_CPU_NAME", "SARSTEREO_NUMBA_CACHE_DIR", "NPY_DISABLE_CPU_FEATURES"):
            print(f"{key}={env[key]}", flush=True)
    if not command:
        return 0
    os.execvpe(command[0], command, env)
    return 127  # pragma: no cover - execvpe does not return


if __name__ == "__main__":
    sys.exit(main())
