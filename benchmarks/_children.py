"""What the benchmarks that run their configurations in child processes share: the plugin reached by its
installed name, and a runner of the script itself with the environment the children need."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def link() -> str:
    """A temporary folder holding ``sar_optical_stereo`` -> this checkout (put it first on ``sys.path``)."""
    sys.path.insert(0, str(REPO / "tools"))
    from plugin_link import plugin_link

    return str(plugin_link("sarstereo-bench-"))


def runner(script: str):
    """``run(*args)``: the script in a fresh Python with ``args``, its last stdout line parsed as JSON (the
    child's stdout and stderr as the exit message where it fails)."""
    env = dict(os.environ)
    env.setdefault("PROJ_DATA", "/usr/share/proj")
    env.setdefault("SARSTEREO_NUMBA_CACHE_DIR", str(REPO / "build" / "numba-cache"))

    def run(*args):
        proc = subprocess.run([sys.executable, script, *args], capture_output=True, text=True, env=env)
        if proc.returncode != 0:
            raise SystemExit(proc.stdout + proc.stderr)
        return json.loads(proc.stdout.strip().splitlines()[-1])

    return run
