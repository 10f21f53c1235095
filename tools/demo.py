"""The main job (``make demo``): run the plugin's algorithms through qgis_process.

Each step is one ``qgis_process run`` on a throw-away profile with the plugin
enabled, exactly as a user's batch script would call it; the summary prints
what each step produced and how long it took.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import qgis_env


def step(name: str, alg: str, params: dict, config: Path, log: list) -> dict:
    print(f"-> {name}: qgis_process run {alg}", flush=True)
    start = time.perf_counter()
    result = qgis_env.run_algorithm(alg, params, config)
    seconds = time.perf_counter() - start
    log.append((name, seconds))
    return result["results"]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output", type=Path, default=Path("demo-output"))
    args = parser.parse_args(argv)
    out = args.output.resolve()
    out.mkdir(parents=True, exist_ok=True)
    config = out / "qgis-profile"
    qgis_env.make_profile(config)
    timings: list[tuple[str, float]] = []
    t0 = time.perf_counter()

    listing = qgis_env.qgis_process(["list"], config)
    ours = [line.strip() for line in listing.stdout.splitlines() if line.strip().startswith("sarstereo:")]
    print(f"Provider sarstereo offers {len(ours)} algorithm(s):")
    for line in ours:
        print("   ", line.replace("\t", "  "))
    if not ours:
        print(listing.stdout[-2000:], listing.stderr[-2000:], file=sys.stderr)
        return 1

    res = step("installation check", "sarstereo:checkinstallation",
               {"OUTPUT_REPORT": out / "installation.html"}, config, timings)
    print(f"   {res['N_CHECKS']} checks, {res['N_FAILED']} failed; report {res['OUTPUT_REPORT']}")

    print("\nSummary")
    for name, seconds in timings:
        print(f"   {name:<28s} {seconds:6.1f} s")
    print(f"   {'total':<28s} {time.perf_counter() - t0:6.1f} s")
    print(f"Outputs are in {out}")
    return 0 if res["N_FAILED"] == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
