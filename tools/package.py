"""Build the zip that QGIS's "Install from ZIP" takes.

Only plugin files go in: the metadata, the package code (plugin/, processing_provider/,
core/), resources, compiled translations, licence and changelog.  Tests, benchmarks,
tools, the venv and version-control files stay out.
"""

from __future__ import annotations

import argparse
import configparser
import subprocess
import sys
import zipfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
PLUGIN_NAME = "sar_optical_stereo"
TOP_FILES = ["metadata.txt", "__init__.py", "icon.png", "LICENSE", "CHANGELOG.md", "README.md"]
PACKAGES = ["plugin", "processing_provider", "core", "resources"]
SKIP_PARTS = {"__pycache__", ".pytest_cache"}
SKIP_SUFFIXES = {".pyc", ".pyo"}


def plugin_version() -> str:
    parser = configparser.ConfigParser(interpolation=None)
    parser.read(REPO / "metadata.txt", encoding="utf-8")
    return parser["general"]["version"]


def package_files() -> list[Path]:
    """Every file that goes into the zip, relative to the repository."""
    files = [Path(name) for name in TOP_FILES if (REPO / name).is_file()]
    for package in PACKAGES:
        for path in sorted((REPO / package).rglob("*")):
            rel = path.relative_to(REPO)
            if path.is_file() and not SKIP_PARTS.intersection(rel.parts) \
                    and path.suffix not in SKIP_SUFFIXES and ".partial-" not in path.name:
                files.append(rel)
    files.extend(sorted(p.relative_to(REPO) for p in (REPO / "i18n").glob("*.qm")))
    return files


def build(output_dir: Path) -> Path:
    qm = list((REPO / "i18n").glob("*.qm"))
    ts = list((REPO / "i18n").glob("*.ts"))
    if len(qm) < len(ts):
        subprocess.run(["make", "-C", str(REPO), "translations"], check=True)
    import make_help  # the HTML help pages, built from README.md (always: the README may have changed)

    make_help.build()
    output_dir.mkdir(parents=True, exist_ok=True)
    target = output_dir / f"{PLUGIN_NAME}-{plugin_version()}.zip"
    tmp = target.with_name(target.name + ".partial")
    with zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_DEFLATED) as zf:
        for rel in package_files():
            zf.write(REPO / rel, f"{PLUGIN_NAME}/{rel.as_posix()}")
    tmp.replace(target)
    return target


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output", type=Path, default=REPO / "dist")
    args = parser.parse_args(argv)
    target = build(args.output)
    with zipfile.ZipFile(target) as zf:
        names = zf.namelist()
    print(f"{target} ({target.stat().st_size / 1024:.0f} KiB, {len(names)} files)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
