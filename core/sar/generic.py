"""The generic SAR geometry JSON format (``docs/generic_sar_json.md``).

A plain, sensor-independent description of a :class:`~.geometry.SarGeometry`
that scene simulators and converters can write.  :func:`write_generic_json`
and :func:`read_generic_json` round-trip a geometry exactly: numbers are
written with Python's shortest exact float representation and times as ISO
8601 UTC with nanoseconds (the resolution of every time in a geometry), so the
projections of the re-read geometry are bit-identical.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

import numpy as np

from ..errors import InputError, MetadataError, OutputError
from ..geodesy import SPEED_OF_LIGHT
from .geometry import DopplerCentroid, GroundRangeConversion, SarGeometry
from .orbit import Orbit, format_utc, parse_utc

__all__ = ["FORMAT_ID", "FORMAT_VERSION", "geometry_from_dict", "geometry_to_dict", "is_generic_json",
           "read_generic_json", "write_generic_json"]

FORMAT_ID = "sar_optical_stereo/sar-geometry"
FORMAT_VERSION = 1


def geometry_to_dict(geometry: SarGeometry) -> dict:
    """The JSON-ready dict of a geometry (canonical keys; see the format document)."""
    orbit = geometry.orbit
    doc = {
        "format": FORMAT_ID,
        "version": FORMAT_VERSION,
        "name": geometry.name,
        "orbit": {
            "reference_time": format_utc(orbit.epoch),
            "interpolation": orbit.method,
            "n_points": orbit.n_points,
            "margin_s": orbit.margin_s,
            "state_vectors": [{"time": t, "position": p, "velocity": v} for t, p, v in orbit.state_vectors()],
        },
        "first_line_time": format_utc(geometry.first_line_time),
        "line_interval": geometry.line_interval,
        "near_range_time": geometry.near_range_time,
        "range_sampling_rate": geometry.range_sampling_rate,
        "n_samples": geometry.n_samples,
        "n_lines": geometry.n_lines,
        "look_side": geometry.look_side,
        "wavelength": geometry.wavelength,
        "product_kind": geometry.kind,
    }
    if geometry.kind == "ground":
        doc["ground_range"] = {
            "spacing": geometry.ground_range_spacing,
            "polynomials": [{"azimuth_time": format_utc(c.azimuth_time), "direction": c.direction,
                             "origin": c.origin, "coefficients": list(c.coefficients)}
                            for c in geometry.ground_range_conversions],
        }
    if geometry.doppler_centroids:
        doc["doppler_centroid"] = [{"azimuth_time": format_utc(d.azimuth_time), "t0": d.t0,
                                    "coefficients": list(d.coefficients)} for d in geometry.doppler_centroids]
    if geometry.bistatic_reference_time is not None:
        doc["bistatic_reference_time"] = geometry.bistatic_reference_time
    if geometry.info:
        doc["info"] = _jsonable(geometry.info)
    return doc


def _jsonable(value):
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, (np.floating, np.integer)):
        return value.item()
    if isinstance(value, np.datetime64):
        return format_utc(value)
    if isinstance(value, (str, int, float, bool)) or value is None:
        return value
    return str(value)


def write_generic_json(geometry: SarGeometry, path) -> Path:
    """Write ``geometry`` as generic SAR geometry JSON; returns the path written."""
    path = Path(os.fspath(path))
    text = json.dumps(geometry_to_dict(geometry), indent=1, allow_nan=False)
    tmp = path.with_name(path.name + ".partial-write")
    try:
        tmp.write_text(text + "\n", encoding="utf-8")
        os.replace(tmp, path)
    except OSError as err:
        tmp.unlink(missing_ok=True)
        raise OutputError(f"Cannot write {path}: {err.strerror}.", "Choose a writable folder.") from err
    return path


class _Doc:
    """Typed access to the JSON document with errors that name the missing key."""

    def __init__(self, data: dict, source: str, where: str = ""):
        if not isinstance(data, dict):
            raise MetadataError(f"{source}: {where or 'the document'} must be a JSON object.")
        self.data, self.source, self.where = data, source, where

    def _name(self, key):
        return f"{self.where}.{key}" if self.where else key

    def has(self, key) -> bool:
        return self.data.get(key) is not None

    def get(self, key, required=True):
        if key not in self.data or self.data[key] is None:
            if required:
                raise MetadataError(f"{self.source}: the key {self._name(key)} is missing.",
                                    "See docs/generic_sar_json.md for the format.")
            return None
        return self.data[key]

    def number(self, key, required=True, positive=False):
        value = self.get(key, required)
        if value is None:
            return None
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise MetadataError(f"{self.source}: {self._name(key)} must be a finite number, not {value!r}.")
        if positive and not value > 0:
            raise MetadataError(f"{self.source}: {self._name(key)} must be positive, not {value!r}.")
        return float(value)

    def integer(self, key):
        value = self.get(key)
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            raise MetadataError(f"{self.source}: {self._name(key)} must be a positive integer, not {value!r}.")
        return int(value)

    def numbers(self, key, length=None):
        value = self.get(key)
        if (not isinstance(value, list) or not value
                or not all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
                           for v in value)):
            raise MetadataError(f"{self.source}: {self._name(key)} must be a list of finite numbers.")
        if length is not None and len(value) != length:
            raise MetadataError(f"{self.source}: {self._name(key)} must hold {length} numbers.")
        return [float(v) for v in value]

    def time(self, key):
        value = self.get(key)
        try:
            return parse_utc(value)
        except MetadataError as err:
            raise MetadataError(f"{self.source}: {self._name(key)}: {err.message}") from err

    def child(self, key, required=True):
        value = self.get(key, required)
        return None if value is None else _Doc(value, self.source, self._name(key))

    def children(self, key):
        value = self.get(key)
        if not isinstance(value, list):
            raise MetadataError(f"{self.source}: {self._name(key)} must be a list.")
        return [_Doc(v, self.source, f"{self._name(key)}[{i}]") for i, v in enumerate(value)]


def geometry_from_dict(data: dict, source: str = "<dict>") -> SarGeometry:
    """A geometry from the parsed JSON document (see the format document).

    Raises:
        MetadataError: a missing or invalid key (named in the message).
    """
    try:
        return _geometry_from_dict(data, source)
    except MetadataError:
        raise
    except InputError as err:  # invalid values caught by Orbit / SarGeometry
        raise MetadataError(f"{source}: {err.message}", err.hint) from err


def _value_or_alternative(doc: _Doc, source: str, key: str, alternative: str, convert) -> float:
    """The positive number under ``key``, else ``convert`` of the one under ``alternative``."""
    if doc.has(key):
        return doc.number(key, positive=True)
    if doc.has(alternative):
        return convert(doc.number(alternative, positive=True))
    raise MetadataError(f"{source}: the key {key} (or {alternative}) is missing.",
                        "See docs/generic_sar_json.md for the format.")


def _geometry_from_dict(data: dict, source: str) -> SarGeometry:
    doc = _Doc(data, source)
    fmt = doc.get("format")
    if fmt != FORMAT_ID:
        raise MetadataError(f"{source}: format {fmt!r} is not {FORMAT_ID!r}.")
    version = doc.get("version")
    if not isinstance(version, int) or not 1 <= version <= FORMAT_VERSION:
        raise MetadataError(f"{source}: unsupported format version {version!r} "
                            f"(this reader knows 1..{FORMAT_VERSION}).", "Update the plugin, or write version 1.")
    od = doc.child("orbit")
    vectors = od.children("state_vectors")
    if len(vectors) < 2:
        raise MetadataError(f"{source}: orbit.state_vectors must hold at least 2 state vectors.")
    times = np.array([v.time("time") for v in vectors], dtype="datetime64[ns]")
    pos = [v.numbers("position", 3) for v in vectors]
    vel = [v.numbers("velocity", 3) for v in vectors]
    method = od.get("interpolation", required=False) or "hermite"
    n_points = od.get("n_points", required=False)
    margin = od.number("margin_s", required=False)
    epoch = od.time("reference_time") if od.has("reference_time") else None
    orbit = Orbit(times, pos, vel, epoch=epoch, method=method, n_points=n_points,
                  margin_s=1.0 if margin is None else margin)
    tau0 = _value_or_alternative(doc, source, "near_range_time", "near_slant_range",
                                 lambda r: 2.0 * r / SPEED_OF_LIGHT)
    fs = _value_or_alternative(doc, source, "range_sampling_rate", "slant_range_spacing",
                               lambda dr: SPEED_OF_LIGHT / (2.0 * dr))
    wavelength = _value_or_alternative(doc, source, "wavelength", "radar_frequency",
                                       lambda f: SPEED_OF_LIGHT / f)
    kind = doc.get("product_kind")
    spacing, convs = None, ()
    if kind == "ground":
        gd = doc.child("ground_range")
        spacing = gd.number("spacing", positive=True)
        convs = tuple(GroundRangeConversion(azimuth_time=p.time("azimuth_time"), direction=p.get("direction"),
                                            origin=p.number("origin"), coefficients=tuple(p.numbers("coefficients")))
                      for p in gd.children("polynomials"))
    dcs = ()
    if doc.has("doppler_centroid"):
        dcs = tuple(DopplerCentroid(azimuth_time=d.time("azimuth_time"), t0=d.number("t0"),
                                    coefficients=tuple(d.numbers("coefficients")))
                    for d in doc.children("doppler_centroid"))
    info = doc.get("info", required=False) or {}
    return SarGeometry(
        orbit=orbit,
        first_line_time=doc.time("first_line_time"),
        line_interval=doc.number("line_interval", positive=True),
        near_range_time=tau0,
        range_sampling_rate=fs,
        n_lines=doc.integer("n_lines"),
        n_samples=doc.integer("n_samples"),
        wavelength=wavelength,
        look_side=doc.get("look_side"),
        kind=kind,
        ground_range_spacing=spacing,
        ground_range_conversions=convs,
        doppler_centroids=dcs,
        bistatic_reference_time=doc.number("bistatic_reference_time", required=False),
        name=str(doc.get("name", required=False) or ""),
        info=dict(info) if isinstance(info, dict) else {},
    )


def is_generic_json(path) -> bool:
    """True when ``path`` is a JSON file declaring this format."""
    path = Path(path)
    if not path.is_file() or path.suffix.lower() != ".json":
        return False
    try:
        with open(path, "rb") as f:
            head = f.read(4096)
    except OSError:
        return False
    return FORMAT_ID.encode() in head


def read_generic_json(path) -> SarGeometry:
    """Read a generic SAR geometry JSON file.

    Raises:
        MetadataError: unreadable JSON, wrong format id/version, missing or invalid keys.
    """
    path = Path(os.fspath(path))
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as err:
        raise MetadataError(f"Cannot read {path}: {err.strerror}.") from err
    except UnicodeDecodeError as err:
        raise MetadataError(f"{path} is not UTF-8 text.") from err
    try:
        data = json.loads(text)
    except json.JSONDecodeError as err:
        raise MetadataError(f"{path} is not valid JSON (line {err.lineno}, column {err.colno}): {err.msg}.",
                            "The file may be truncated or damaged.") from err
    return geometry_from_dict(data, str(path))
