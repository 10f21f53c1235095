"""Sentinel-1 reader and model against the real annotations' geolocation grids (../shared/data)."""

import json
import shutil
from dataclasses import replace

import numpy as np
import pytest

from sar_optical_stereo.core.errors import MetadataError
from sar_optical_stereo.core.geodesy import SPEED_OF_LIGHT, geodetic_to_ecef
from sar_optical_stereo.core.sar import read_sar_metadata
from sar_optical_stereo.core.sar.geometry import SarGeometry
from sar_optical_stereo.core.sar.sentinel1 import (
    col_to_pixel,
    find_annotations,
    line_to_row,
    pixel_to_col,
    read_sentinel1,
    read_sentinel1_product,
    row_to_line,
)

pytestmark = pytest.mark.shared_data

SM_SLC = "S1A_S3_SLC__1SDV_20210401T152855_20210401T152914_037258_04638E_6001.SAFE"
IW_GRD = "S1B_IW_GRDH_1SDV_20210401T052623_20210401T052648_026269_032297_ECC8.SAFE"
#: what this model holds for every grid point, (col, row) px: far inside the accuracy goal of 0.05 px.
#: Measured SM |dcol| 5.6e-4, |drow| 3.0e-3; IW |dcol| 3.5e-6, |drow| 3.4e-3 (here and generic): 2-3x those
GRID_TOL_PX = {"SM": (1.5e-3, 8e-3), "IW": (1e-5, 0.01)}
#: localise(col, row, h) of a grid point vs its lat/lon, m (measured 0.011 SM, 0.035 IW, here and generic)
LOCALISE_TOL_M = {"SM": 0.03, "IW": 0.1}


@pytest.fixture(scope="module")
def s1(shared_data):
    root = shared_data / "s1_annotation"
    return {"SM": read_sentinel1_product(root / SM_SLC), "IW": read_sentinel1_product(root / IW_GRD),
            "root": root}


def _grid_errors(geometry: SarGeometry, grid):
    col, row = geometry.project(grid.longitude, grid.latitude, grid.height)
    col0, row0 = grid.cols_rows()
    return col - col0, row - row0


def test_pixel_and_line_conversions_are_half_a_pixel():
    assert pixel_to_col(0) == 0.5 and line_to_row(10) == 10.5
    assert col_to_pixel(pixel_to_col(123.25)) == 123.25 and row_to_line(0.5) == 0.0


def test_reads_folder_manifest_and_annotation_alike(s1):
    root = s1["root"]
    ann = find_annotations(root / SM_SLC)
    assert [(a["swath"], a["polarisation"]) for a in ann] == [("S3", "VH")]
    geoms = [read_sar_metadata(root / SM_SLC), read_sar_metadata(root / SM_SLC / "manifest.safe"),
             read_sar_metadata(ann[0]["path"])]
    cols = [g.project(43.2, -12.0, 10.0) for g in geoms]
    assert cols[0] == cols[1] == cols[2]
    sm = s1["SM"].geometry
    assert sm.kind == "slant" and sm.image_size == (18998, 36895) and sm.look_side == "right"
    assert abs(sm.wavelength - SPEED_OF_LIGHT / 5.405000454334350e09) < 2e-17  # m; measured 0 (ulp 6.9e-18)
    assert len(sm.orbit.t) == 14 and len(s1["SM"].grid) == 945
    iw = s1["IW"].geometry
    assert iw.kind == "ground" and iw.image_size == (25788, 16685) and iw.ground_range_spacing == 10.0
    assert len(iw.ground_range_conversions) == 28 and len(s1["IW"].grid) == 210
    assert iw.info["polarisation"] == "VV" and iw.info["mode"] == "IW"


def test_polarisation_choice_names_what_is_available(s1):
    root = s1["root"]
    assert read_sentinel1(root / IW_GRD, polarisation="vv").info["polarisation"] == "VV"
    with pytest.raises(MetadataError, match="available: IW VV") as err:
        read_sentinel1(root / IW_GRD, polarisation="VH")
    assert "missing on disk" in str(err.value)  # the manifest lists the VH annotation, the folder lacks it
    with pytest.raises(MetadataError, match="swath"):
        read_sentinel1(root / SM_SLC, swath="S1")


@pytest.mark.parametrize("product", ["SM", "IW"])
def test_every_geolocation_grid_point_is_reproduced(s1, product, artifacts):
    """lat, lon, height -> (line, pixel) of all grid points: goal 0.05 px, tolerances GRID_TOL_PX.

    Measured: SM SLC max |dcol| 0.0006, |drow| 0.0030 px; IW GRD max |dcol| < 0.0001, |drow| 0.0034 px.
    """
    p = s1[product]
    dcol, drow = _grid_errors(p.geometry, p.grid)
    figures = {"max_abs_dcol_px": float(np.abs(dcol).max()), "rms_dcol_px": float(np.sqrt(np.mean(dcol**2))),
               "max_abs_drow_px": float(np.abs(drow).max()), "rms_drow_px": float(np.sqrt(np.mean(drow**2))),
               "points": len(dcol)}
    (artifacts / f"s1_grid_{product}.json").write_text(json.dumps(figures, indent=1))
    col_tol, row_tol = GRID_TOL_PX[product]
    assert figures["max_abs_dcol_px"] < col_tol, figures
    assert figures["max_abs_drow_px"] < row_tol, figures


@pytest.mark.parametrize("product", ["SM", "IW"])
def test_grid_azimuth_and_range_times_are_the_zero_doppler_solution(s1, product):
    """geo2rdr of each grid point vs its annotated azimuthTime (1e-6 s rounding: tol 3e-6 s) and range (0.05 mm)."""
    p = s1[product]
    t, r = p.geometry.geo2rdr(p.grid.longitude, p.grid.latitude, p.grid.height)
    t_grid = p.geometry.orbit.seconds(p.grid.azimuth_time)
    assert np.abs(t - t_grid).max() < 3e-6  # s; measured 2.0e-6, 1.1e-6 (the annotation prints microseconds)
    # m; measured 1.8e-5 (SM and IW, here and generic)
    assert np.abs(r - 0.5 * SPEED_OF_LIGHT * p.grid.slant_range_time).max() < 5e-5


@pytest.mark.parametrize("product", ["SM", "IW"])
def test_localise_returns_the_grid_latitudes_and_longitudes(s1, product):
    p = s1[product]
    col, row = p.grid.cols_rows()
    lon, lat = p.geometry.localise(col, row, p.grid.height)
    a = np.stack(geodetic_to_ecef(lon, lat, p.grid.height))
    b = np.stack(geodetic_to_ecef(p.grid.longitude, p.grid.latitude, p.grid.height))
    err_m = np.linalg.norm(a - b, axis=0)
    assert err_m.max() < LOCALISE_TOL_M[product], err_m.max()


@pytest.mark.parametrize("product, offset_range", [("SM", (1.0e-4, 1.4e-4)), ("IW", (0.5e-5, 3.0e-5))])
def test_plain_zero_doppler_shows_the_azimuth_offset_that_the_annotated_velocities_remove(s1, product,
                                                                                          offset_range):
    """The 1.2e-4 s offset (SM) is the Doppler equation evaluated with d(position)/dt.

    Same orbit, Hermite interpolation (velocity = derivative of positions): the SM
    grid's zero-Doppler times come out 1.0e-4..1.4e-4 s late (measured 1.23e-4 s mean,
    0.24 line), the IW GRD's 0.5e-5..3e-5 s; with the annotated velocities (the
    reader's model) the mean offset is < 2e-6 s for both.
    """
    p = s1[product]
    g = p.geometry
    t_grid = g.orbit.seconds(p.grid.azimuth_time)
    hermite = replace(g, orbit=g.orbit.with_method("hermite"))
    t_h, _ = hermite.geo2rdr(p.grid.longitude, p.grid.latitude, p.grid.height)
    t_a, _ = g.geo2rdr(p.grid.longitude, p.grid.latitude, p.grid.height)
    lo, hi = offset_range
    assert lo < np.mean(t_h - t_grid) < hi  # s; measured 1.23e-4 (SM), 1.5e-5 (IW)
    assert abs(np.mean(t_a - t_grid)) < 2e-6  # s; measured 9.2e-7, 1.0e-6 (the times' 1 us printing)


def test_bistatic_residual_is_what_separates_grid_times_from_line_times(s1):
    """azimuthTime - (first line + line * interval) = (tau - tau_ref) / 2 for every grid point (3e-6 s)."""
    for product in ("SM", "IW"):
        p = s1[product]
        g = p.geometry
        t_line = g.row_to_line_time(line_to_row(p.grid.line))
        t_grid = g.orbit.seconds(p.grid.azimuth_time)
        expected = 0.5 * (p.grid.slant_range_time - g.bistatic_reference_time)
        # s; measured 1.46e-6 (SM: the grid's 1 us printing) and 5.1e-6 (IW: tau_ref estimated from the IW2
        # receive window), here and generic
        tol = 3e-6 if product == "SM" else 1e-5
        assert np.abs((t_grid - t_line) - expected).max() < tol
        # without the residual the rows would be off by up to 0.14 (SM) / 0.18 (IW) line
        assert np.abs(expected).max() / g.line_interval > 0.1


def test_round_trip_on_the_real_geometries(s1):
    for product in ("SM", "IW"):
        g = s1[product].geometry
        rng = np.random.default_rng(3)
        w, hgt = g.image_size
        col = np.r_[0.0, w, rng.uniform(0, w, 5000)]
        row = np.r_[hgt, 0.0, rng.uniform(0, hgt, 5000)]
        h = np.r_[-500.0, 9000.0, rng.uniform(-500, 9000, 5000)]
        lon, lat = g.localise(col, row, h)
        col2, row2 = g.project(lon, lat, h)
        # px; round-off: 32 ulp of ECEF coordinates (9.3e-10 m each, 3e-8 m) in each of the two solves, in pixels of
        # >= 1 m: 6e-8 px; measured 1.2e-9 (SM), 3.8e-10 (IW) here, 1.2e-9, 4.5e-10 generic
        assert max(np.abs(col2 - col).max(), np.abs(row2 - row).max()) < 1e-7


def test_tops_slc_is_refused_with_a_clear_message(s1, tmp_path):
    src = find_annotations(s1["root"] / SM_SLC)[0]["path"]
    text = src.read_text(encoding="utf-8")
    text = text.replace("<mode>S3</mode>", "<mode>IW</mode>", 1)
    text = text.replace('<burstList count="0"/>', '<burstList count="9"></burstList>')
    target = tmp_path / "s1a-iw1-slc-vv-20210401t152855-20210401t152914-037258-04638e-004.xml"
    target.write_text(text, encoding="utf-8")
    with pytest.raises(MetadataError, match=r"IW SLC \(9 bursts\).*not supported yet"):
        read_sentinel1(target)


def test_incomplete_or_truncated_annotations_name_the_problem(s1, tmp_path):
    src = find_annotations(s1["root"] / SM_SLC)[0]["path"]
    text = src.read_text(encoding="utf-8")
    missing = tmp_path / "s1a-s3-slc-vh-20210401t152855-20210401t152914-037258-04638e-001.xml"
    missing.write_text(text.replace("<azimuthTimeInterval>", "<azimuthTimeIntervalX>")
                       .replace("</azimuthTimeInterval>", "</azimuthTimeIntervalX>"), encoding="utf-8")
    with pytest.raises(MetadataError, match="azimuthTimeInterval is missing"):
        read_sentinel1(missing)
    truncated = tmp_path / "s1a-s3-slc-vh-20210401t152855-20210401t152914-037258-04638e-002.xml"
    truncated.write_text(text[: len(text) // 2], encoding="utf-8")
    with pytest.raises(MetadataError, match="not well-formed"):
        read_sentinel1(truncated)
    # a SAFE folder without annotations
    safe = tmp_path / "EMPTY.SAFE"
    safe.mkdir()
    shutil.copy(s1["root"] / SM_SLC / "manifest.safe", safe / "manifest.safe")
    with pytest.raises(MetadataError, match="no annotation folder"):
        read_sar_metadata(safe)
