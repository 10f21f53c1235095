"""What the plugin costs QGIS at start-up: import, provider load, qgis_process list.

Peer in the same run: qgis_process on a profile without the plugin.
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tools"))
import qgis_env  # noqa: E402


def _time(cmd, env, runs=5):
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        subprocess.run(cmd, env=env, capture_output=True, check=True)
        times.append(time.perf_counter() - start)
    return statistics.median(times), min(times), max(times)


def main() -> int:
    tmp = Path(tempfile.mkdtemp(prefix="sarstereo-bench-"))
    link = tmp / "import"
    link.mkdir()
    (link / "sar_optical_stereo").symlink_to(REPO, target_is_directory=True)
    env = qgis_env.qgis_environment()
    env["PYTHONPATH"] = os.pathsep.join([str(link), env.get("PYTHONPATH", "")])

    code_core = "import sar_optical_stereo.core.progress, sar_optical_stereo.core.io.outputs"
    code_base = "pass"
    base = _time([sys.executable, "-c", code_base], env)
    core = _time([sys.executable, "-c", code_core], env)
    print(f"python start (peer)            median {base[0]*1e3:7.1f} ms"
          f"  (min {base[1]*1e3:.1f}, max {base[2]*1e3:.1f})")
    print(f"python start + import core     median {core[0]*1e3:7.1f} ms  -> core import {1e3*(core[0]-base[0]):.1f} ms")

    with_plugin = tmp / "with"
    without_plugin = tmp / "without"
    qgis_env.make_profile(with_plugin)
    without_plugin.mkdir()
    cmd = [qgis_env.QGIS_PROCESS, "list"]
    t_without = _time(cmd, qgis_env.qgis_environment(without_plugin))
    t_with = _time(cmd, qgis_env.qgis_environment(with_plugin))
    print(f"qgis_process list, no plugin   median {t_without[0]:7.3f} s"
          f"  (min {t_without[1]:.3f}, max {t_without[2]:.3f})")
    print(f"qgis_process list, plugin      median {t_with[0]:7.3f} s  (min {t_with[1]:.3f}, max {t_with[2]:.3f})")
    print(f"plugin_load_overhead_s={t_with[0] - t_without[0]:.3f}")
    print(f"cores={os.cpu_count()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
