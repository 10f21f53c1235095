"""Throw-away QGIS profiles with the plugin linked in and enabled, and qgis_process.

Used by the tests, ``make demo`` and ``make install-plugin``.  Debian's
``/usr/bin/qgis_process`` wrapper is broken on 3.22 (it passes
``--noversioncheck``), so the binary ``qgis_process.bin`` is called directly.
"""

from __future__ import annotations

import argparse
import configparser
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
PLUGIN_NAME = "sar_optical_stereo"
QGIS_PROCESS = shutil.which("qgis_process.bin") or "/usr/bin/qgis_process.bin"


def qgis_environment(config_path: Path | None = None) -> dict[str, str]:
    """Environment for a headless QGIS that sees the venv's packages."""
    env = dict(os.environ)
    env.setdefault("QT_QPA_PLATFORM", "offscreen")
    env.setdefault("PROJ_DATA", "/usr/share/proj")
    env.setdefault("XDG_RUNTIME_DIR", "/tmp/runtime-" + str(os.getuid()))
    venv_bin = Path(sys.prefix) / "bin"
    if (venv_bin / "python").exists():
        env["PATH"] = f"{venv_bin}{os.pathsep}{env.get('PATH', '')}"
        site = next((Path(sys.prefix) / "lib").glob("python3*/site-packages"), None)
        if site is not None:
            env["PYTHONPATH"] = os.pathsep.join(p for p in (str(site), env.get("PYTHONPATH")) if p)
    if config_path is not None:
        env["QGIS_CUSTOM_CONFIG_PATH"] = str(config_path)
    return env


def enable_plugin_in_ini(profile: Path, name: str = PLUGIN_NAME) -> None:
    """Mark the plugin enabled in ``<profile>/QGIS/QGIS3.ini`` (what the plugin manager does)."""
    ini = profile / "QGIS" / "QGIS3.ini"
    ini.parent.mkdir(parents=True, exist_ok=True)
    parser = configparser.RawConfigParser()
    parser.optionxform = str  # keep the key's case
    if ini.exists():
        parser.read(ini, encoding="utf-8")
    if not parser.has_section("PythonPlugins"):
        parser.add_section("PythonPlugins")
    parser.set("PythonPlugins", name, "true")
    with open(ini, "w", encoding="utf-8") as fh:
        parser.write(fh, space_around_delimiters=False)


def make_profile(config_path: Path, plugin_source: Path = REPO, link: bool = True) -> Path:
    """Create ``config_path/profiles/default`` with the plugin installed and enabled.

    Args:
        config_path: the folder QGIS_CUSTOM_CONFIG_PATH points to.
        plugin_source: the plugin folder (the checkout, or an unzipped package).
        link: symlink the plugin (True) or expect it already copied (False).
    Returns:
        the profile folder.
    """
    profile = Path(config_path) / "profiles" / "default"
    plugins = profile / "python" / "plugins"
    plugins.mkdir(parents=True, exist_ok=True)
    target = plugins / PLUGIN_NAME
    if link:
        if target.is_symlink() or target.exists():
            if target.is_symlink() or target.is_file():
                target.unlink()
            else:
                shutil.rmtree(target)
        target.symlink_to(Path(plugin_source).resolve(), target_is_directory=True)
    enable_plugin_in_ini(profile)
    return profile


def qgis_process(args: list[str], config_path: Path, timeout: float = 600,
                 check: bool = False) -> subprocess.CompletedProcess:
    """Run ``qgis_process.bin ARGS`` on the profile at ``config_path``."""
    return subprocess.run(
        [QGIS_PROCESS, *args], env=qgis_environment(config_path), capture_output=True,
        text=True, timeout=timeout, check=check,
    )


def run_algorithm(alg: str, params: dict[str, object], config_path: Path,
                  timeout: float = 600) -> dict:
    """Run one algorithm through qgis_process --json and return its parsed output.

    Raises RuntimeError with qgis_process's own output when it fails.
    """
    args = ["--json", "run", alg, "--"] + [f"{k}={v}" for k, v in params.items()]
    proc = qgis_process(args, config_path, timeout=timeout)
    if proc.returncode != 0:
        raise RuntimeError(
            f"qgis_process {alg} failed ({proc.returncode}):\n{proc.stdout[-4000:]}\n{proc.stderr[-4000:]}"
        )
    start = proc.stdout.find("{")
    return json.loads(proc.stdout[start:])


def run_desktop(script: Path, config_path: Path, timeout: float = 180,
                screen: str = "1600x1000x24", env: dict[str, str] | None = None
                ) -> subprocess.CompletedProcess:
    """Start the real QGIS desktop under xvfb-run and run ``script`` in it (--code).

    The script must quit QGIS itself (``QApplication.instance().quit()``); a QTimer
    in it lets the window settle first.
    """
    full_env = qgis_environment(config_path)
    full_env.pop("QT_QPA_PLATFORM", None)  # a real (virtual) X screen this time
    full_env.update(env or {})
    cmd = ["xvfb-run", "-a", "-s", f"-screen 0 {screen}", "qgis", "--nologo", "--noversioncheck",
           "--code", str(script)]
    return subprocess.run(cmd, env=full_env, capture_output=True, text=True, timeout=timeout)


#: where ``make qgis`` keeps the desktop's profile of this checkout (``--profiles-path``)
DESKTOP_PROFILES = REPO / "build" / "qgis-profile"


def desktop_command(profiles_path: Path = DESKTOP_PROFILES, extra: list[str] | None = None
                    ) -> tuple[list[str], dict[str, str]]:
    """The QGIS desktop of this checkout: (argv, environment) of ``qgis --profiles-path <profiles_path>`` whose
    ``default`` profile has the checkout linked as the plugin and enabled, and whose Python sees the venv's
    packages (numba, opencv-python-headless, laspy...) besides QGIS's own.  ``make qgis`` runs it."""
    make_profile(Path(profiles_path))
    env = qgis_environment()
    if "QT_QPA_PLATFORM" not in os.environ:
        env.pop("QT_QPA_PLATFORM", None)  # a real screen: not the offscreen platform of the headless runs
    return ["qgis", "--profiles-path", str(Path(profiles_path).resolve()), *(extra or [])], env


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("profile", help="create a throw-away profile with the plugin enabled")
    p.add_argument("config_path", type=Path)
    p = sub.add_parser("install", help="link the checkout into a user profile and enable it")
    p.add_argument("--profile", type=Path, default=Path.home() / ".local/share/QGIS/QGIS3/profiles/default")
    p = sub.add_parser("desktop", help="start the QGIS desktop with this checkout's profile and packages")
    p.add_argument("--profiles-path", type=Path, default=DESKTOP_PROFILES)
    p.add_argument("qgis_args", nargs=argparse.REMAINDER, help="passed on to qgis")
    args = parser.parse_args(argv)
    if args.cmd == "desktop":
        cmd, env = desktop_command(args.profiles_path, args.qgis_args)
        print(f"{' '.join(cmd)}  (plugin: {REPO}; packages: {env.get('PYTHONPATH', '')})", flush=True)
        os.execvpe(cmd[0], cmd, env)
    if args.cmd == "profile":
        print(make_profile(args.config_path))
    else:
        plugins = args.profile / "python" / "plugins"
        plugins.mkdir(parents=True, exist_ok=True)
        target = plugins / PLUGIN_NAME
        if target.is_symlink():
            target.unlink()
        elif target.exists():
            print(f"{target} exists and is not a link; remove it first", file=sys.stderr)
            return 1
        target.symlink_to(REPO, target_is_directory=True)
        enable_plugin_in_ini(args.profile)
        print(f"linked {target} -> {REPO} and enabled it in {args.profile / 'QGIS/QGIS3.ini'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
