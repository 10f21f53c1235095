"""The rigorous sensor model of a SICD image: SICD Volume 3's image-to-scene and scene-to-image projection.

Every image point lies on an R/Rdot contour: the ground points whose range ``R`` and range rate ``Rdot``
relative to the aperture reference point (ARP) at the point's centre of aperture (COA) time are those the
image grid assigns to it.  The chain, for GDAL ``(col, row)``:

1. SICD indices (pixel centres) and grid coordinates in metres from the SCP::

       row_s = row - 0.5 + FirstRow,  col_s = col - 0.5 + FirstCol
       xrow = (row_s - SCPPixel.Row) * Row.SS,  ycol = (col_s - SCPPixel.Col) * Col.SS

2. the COA time ``t = TimeCOAPoly(xrow, ycol)`` and the sensor there: monostatic ``ARP = ARPPoly(t)``,
   ``VARP = ARPPoly'(t)``; bistatic the transmit APC at ``t - |Tx(t) - GRP(t)| / c`` and the receive APC at
   ``t + |Rcv(t) - GRP(t)| / c`` (GRP: ``Position/GRPPoly``), ranges and rates averaged over both;
3. ``R``/``Rdot`` from the grid (:func:`grid_to_r_rdot`): ``RGAZIM`` with the polar format (polar angle
   ``PolarAngPoly(t)``, scale factor ``SpatialFreqSFPoly(theta)``) or with range-azimuth compression
   (``AzSF``), ``RGZERO`` from the INCA parameters (``R_CA_SCP``, ``TimeCAPoly``, ``DRateSFPoly``), and
   ``XRGYCR``/``XCTYAT``/``PLANE`` from the image plane point ``SCP + xrow uRow + ycol uCol``;
4. image to scene (:meth:`SicdModel.localise`): the ground point at height h on that contour, on the side
   ``SCPCOA/SideOfTrack`` says, by a 2-D Newton iteration in east/north on the ellipsoid raised by h with the
   analytic Jacobian of ``R`` and ``Rdot`` (converged to < 1e-8 m);
5. scene to image (:meth:`SicdModel.project`): the grid coordinates whose contour passes through the point,
   by a 2-D Newton iteration in (xrow, ycol) from its projection into the image plane along the slant plane
   normal (converged to < 1e-9 m of grid coordinate).

Volume 3's own iterations (ground-plane steps, 1 m height and 1 mm ground thresholds) converge to the same
points; this module solves each to round-off, so that an RPC fitted to it carries only its own error.
``ErrorStatistics/AdjustableParameterOffsets`` are refused on reading (:mod:`.sicd`), not applied.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from ..geodesy import SPEED_OF_LIGHT, WGS84_A, WGS84_E2, ecef_to_geodetic, enu_basis, geodetic_to_ecef
from ..io.display import SICD_ORDER
from ..sensor import EARTH_HEIGHTS, Failure, check_on_failure, on_earth, screen_pixels, settle_failures
from .sicd import SicdMetadata, gdal_from_sicd, read_sicd_file, sicd_from_gdal

__all__ = ["SicdModel", "grid_to_r_rdot", "read_sicd"]

_LOCALISE_TOL_M = 1e-8     # Newton step (m on the ground) below which a localisation is converged
_PROJECT_TOL_M = 1e-9      # Newton step (m of grid coordinate) below which a projection is converged
_MAX_ITER = 30
_FD_STEP_M = 0.5           # finite-difference step (m of grid coordinate) of the projection's Jacobian


def _dot(a, b):
    return np.einsum("...i,...i->...", a, b)


class _Sensor:
    """The sensor at the COA times of image points: positions and velocities, and R/Rdot of scene points."""

    def __init__(self, meta: SicdMetadata, t):
        t = np.asarray(t, np.float64)
        if not meta.is_bistatic:
            self.pos = [meta.arp_poly(t)]
            self.vel = [meta.arp_poly.deriv()(t)]
            return
        b = meta.bistatic
        grp = b["grp_poly"](t)
        t_tx = t - np.linalg.norm(b["tx_poly"](t) - grp, axis=-1) / SPEED_OF_LIGHT
        t_rc = t + np.linalg.norm(b["rcv_poly"](t) - grp, axis=-1) / SPEED_OF_LIGHT
        self.pos = [b["tx_poly"](t_tx), b["rcv_poly"](t_rc)]
        self.vel = [b["tx_poly"].deriv()(t_tx), b["rcv_poly"].deriv()(t_rc)]

    def take(self, idx) -> _Sensor:
        """The sensor of a subset of the points (Newton iterations shrink their active set)."""
        out = _Sensor.__new__(_Sensor)
        out.pos = [p[idx] for p in self.pos]
        out.vel = [v[idx] for v in self.vel]
        return out

    def r_rdot(self, point, jacobian: bool = False):
        """(R, Rdot) of scene points (ECF, (..., 3)) averaged over the APCs; with ``jacobian`` also their
        gradients with respect to the point, (..., 3) each."""
        r_sum = rdot_sum = 0.0
        dr_sum = drdot_sum = 0.0
        for pos, vel in zip(self.pos, self.vel):
            los = pos - point
            r = np.linalg.norm(los, axis=-1)
            u = los / r[..., None]
            rdot = _dot(vel, u)
            r_sum = r_sum + r
            rdot_sum = rdot_sum + rdot
            if jacobian:
                dr_sum = dr_sum - u
                drdot_sum = drdot_sum - (vel - rdot[..., None] * u) / r[..., None]
        n = len(self.pos)
        if jacobian:
            return r_sum / n, rdot_sum / n, dr_sum / n, drdot_sum / n
        return r_sum / n, rdot_sum / n


def grid_to_r_rdot(meta: SicdMetadata, xrow, ycol):
    """The COA sensor and the R/Rdot contour (m, m/s) of grid coordinates (m from the SCP), for every grid type
    SICD defines.  Returns ``(sensor, R, Rdot)``."""
    xrow, ycol = np.broadcast_arrays(np.asarray(xrow, np.float64), np.asarray(ycol, np.float64))
    t = meta.time_coa(xrow, ycol)
    sensor = _Sensor(meta, t)
    grid = meta.grid_type
    if grid in ("XRGYCR", "XCTYAT", "PLANE"):
        ip = meta.scp_ecf + xrow[..., None] * meta.row_uvect + ycol[..., None] * meta.col_uvect
        r, rdot = sensor.r_rdot(ip)
        return sensor, r, rdot
    if grid == "RGZERO":
        inca = meta.inca
        r_ca = inca["r_ca_scp"] + xrow
        t_ca = inca["time_ca_poly"](ycol)
        v_ca = np.linalg.norm(meta.arp_poly.deriv()(t_ca), axis=-1)
        drsf = inca["drate_sf_poly"](xrow, ycol)
        dt = t - t_ca
        r = np.sqrt(r_ca ** 2 + drsf * v_ca ** 2 * dt ** 2)
        return sensor, r, drsf / r * v_ca ** 2 * dt
    # RGAZIM
    r_scp, rdot_scp = sensor.r_rdot(meta.scp_ecf)
    if meta.image_form_algo == "RGAZCOMP":
        speed = np.linalg.norm(sensor.vel[0], axis=-1)
        return sensor, r_scp + xrow, rdot_scp - speed * meta.az_sf * ycol
    pfa = meta.pfa
    theta = pfa["polar_ang_poly"](t)
    dtheta = pfa["polar_ang_poly"].deriv()(t)
    ksf = pfa["spatial_freq_sf_poly"](theta)
    dksf = pfa["spatial_freq_sf_poly"].deriv()(theta)
    dphi_dka = xrow * np.cos(theta) + ycol * np.sin(theta)
    dphi_dkc = -xrow * np.sin(theta) + ycol * np.cos(theta)
    return sensor, r_scp + ksf * dphi_dka, rdot_scp + (dksf * dphi_dka + ksf * dphi_dkc) * dtheta


def _radii(lat_deg, h):
    """Meridian and prime-vertical radii of curvature raised by h (m): the ground metres per radian of latitude
    and (times cos lat) of longitude."""
    s2 = np.sin(np.radians(lat_deg)) ** 2
    w = np.sqrt(1.0 - WGS84_E2 * s2)
    return WGS84_A * (1.0 - WGS84_E2) / w ** 3 + h, WGS84_A / w + h


class SicdModel:
    """SICD Volume 3's projection as a :class:`core.sensor.SensorModel` (see the module's text).

    Args:
        meta: the SICD metadata (:func:`core.sar.sicd.read_sicd_xml`).
        name: a short label (the file's name).
    """

    #: how the image's pixels are ordered (``core.io.display.PIXEL_ORDER_KEY``): rows along range
    pixel_order = SICD_ORDER

    def __init__(self, meta: SicdMetadata, name: str = ""):
        self.meta = meta
        self.name = name or Path(meta.source).name
        self.source = self.name
        m = meta
        self.info = {"format": f"SICD {m.version}", "mission": m.collector, "mode": m.mode,
                     "grid": m.grid_type, "image_formation": m.image_form_algo, "collect_type": m.collect_type}
        # the slant plane normal at the SCP's COA (the direction scene points move along into the image plane):
        # look x (pointing vector x its time derivative), i.e. -dR/dP x -dRdot/dP, averaged over the APCs
        _, _, dr, drdot = _Sensor(m, np.array(m.scp_time)).r_rdot(m.scp_ecf, jacobian=True)
        spn = m.look * np.cross(dr, drdot)
        self._u_spn = spn / np.linalg.norm(spn)
        ipn = np.cross(m.row_uvect, m.col_uvect)
        self._u_ipn = ipn / np.linalg.norm(ipn)
        cos_rc = float(m.row_uvect @ m.col_uvect)
        self._plane_inv = np.array([[1.0, -cos_rc], [-cos_rc, 1.0]]) / (1.0 - cos_rc ** 2)

    # --- SensorModel ------------------------------------------------------------------------------------------
    @property
    def image_size(self) -> tuple[int, int]:
        return self.meta.image_size

    @property
    def height_range(self) -> tuple[float, float]:
        return EARTH_HEIGHTS

    def ground_valid(self, lon, lat, h) -> np.ndarray:
        return on_earth(lon, lat, h)

    def describe(self) -> str:
        m = self.meta
        return (f"SICD {m.version} {m.collector or ''} {m.mode or ''} ({self.name}): {m.collect_type.lower()}, grid "
                f"{m.grid_type}, {m.image_form_algo}, image plane {m.image_plane}, {m.num_cols} x {m.num_rows} px, "
                f"{'left' if m.look > 0 else 'right'}-looking, spacing {m.row_ss:.4g} m (rows) x {m.col_ss:.4g} m "
                "(columns)").replace("  ", " ")

    def __repr__(self) -> str:
        return f"SicdModel({self.name}: {self.meta.grid_type}, {self.meta.num_cols} x {self.meta.num_rows} px)"

    def fit_notes(self, window=None) -> list[str]:
        return []

    # --- image <-> grid ---------------------------------------------------------------------------------------
    def grid_from_pixel(self, col, row):
        """GDAL (col, row) -> grid coordinates (xrow, ycol), m from the SCP (:func:`core.sar.sicd.sicd_from_gdal`
        gives the stored image's SICD indices; ``FirstRow``/``FirstCol`` place them in the full image)."""
        m = self.meta
        row_s, col_s = sicd_from_gdal(col, row)
        return (row_s + m.first_row - m.scp_row) * m.row_ss, (col_s + m.first_col - m.scp_col) * m.col_ss

    def pixel_from_grid(self, xrow, ycol):
        """Grid coordinates (m from the SCP) -> GDAL (col, row)."""
        m = self.meta
        return gdal_from_sicd(np.asarray(xrow, np.float64) / m.row_ss + m.scp_row - m.first_row,
                              np.asarray(ycol, np.float64) / m.col_ss + m.scp_col - m.first_col)

    # --- image to scene ----------------------------------------------------------------------------------------
    def _start(self, xrow, ycol, h):
        """A start on the contour's side: the image plane point moved along the slant plane normal to height h."""
        m = self.meta
        ip = m.scp_ecf + xrow[..., None] * m.row_uvect + ycol[..., None] * m.col_uvect
        for _ in range(3):  # the normal is not vertical: a few steps to reach h
            lon, lat, hh = ecef_to_geodetic(ip[..., 0], ip[..., 1], ip[..., 2])
            _, _, up = enu_basis(lon, lat)
            ip = ip + ((h - hh) / _dot(up, self._u_spn))[..., None] * self._u_spn
        lon, lat, _ = ecef_to_geodetic(ip[..., 0], ip[..., 1], ip[..., 2])
        return lon, lat

    def _on_contour(self, sensor, xrow, ycol, r, rdot, h, todo):
        """Ground points (lon, lat) at heights h on the contours (R, Rdot); NaN and False where unconverged."""
        n = r.size
        lon = np.full(n, np.nan)
        lat = np.full(n, np.nan)
        ok = np.zeros(n, bool)
        idx = np.flatnonzero(todo)
        if idx.size == 0:
            return lon, lat, ok
        lo, la = self._start(xrow[idx], ycol[idx], h[idx])
        hh, r_todo, rdot_todo = h[idx], r[idx], rdot[idx]
        sub = sensor.take(idx)
        active = np.ones(idx.size, bool)
        for _ in range(_MAX_ITER):
            a = np.flatnonzero(active)
            if a.size == 0:
                break
            p = np.stack(geodetic_to_ecef(lo[a], la[a], hh[a]), axis=-1)
            pr, prd, dr, drd = sub.take(a).r_rdot(p, jacobian=True)
            east, north, _ = enu_basis(lo[a], la[a])
            j = np.stack([np.stack([_dot(dr, east), _dot(dr, north)], -1),
                          np.stack([_dot(drd, east), _dot(drd, north)], -1)], -2)
            f = np.stack([r_todo[a] - pr, rdot_todo[a] - prd], -1)
            with np.errstate(all="ignore"):
                step = np.linalg.solve(j, f[..., None])[..., 0]
            rm, rn = _radii(la[a], hh[a])
            la[a] = la[a] + np.degrees(step[:, 1] / rm)
            lo[a] = lo[a] + np.degrees(step[:, 0] / (rn * np.cos(np.radians(la[a]))))
            size = np.hypot(step[:, 0], step[:, 1])
            done = size < _LOCALISE_TOL_M
            bad = ~np.isfinite(size)
            active[a[done | bad]] = False
            lo[a[bad]] = np.nan
        converged = np.isfinite(lo) & ~active
        if not self.meta.is_bistatic:
            # the side of track: a left-looking ARP (look +1) sees the point left of its velocity, where
            # (V x (P - ARP)) . ARP > 0; the contour's mirror point on the other side is refused
            p = np.stack(geodetic_to_ecef(np.where(converged, lo, 0.0), np.where(converged, la, 0.0), hh), -1)
            converged &= self.meta.look * _dot(np.cross(sub.vel[0], p - sub.pos[0]), sub.pos[0]) > 0
        lon[idx[converged]] = lo[converged]
        lat[idx[converged]] = la[converged]
        ok[idx[converged]] = True
        return lon, lat, ok

    def localise(self, col, row, h, on_failure: str = "raise"):
        """Ground points (lon, lat) of GDAL (col, row) at ellipsoidal heights h (m); see
        :class:`core.sensor.SensorModel` for ``on_failure``."""
        check_on_failure(on_failure)
        col, row, h = np.broadcast_arrays(*(np.asarray(v, np.float64) for v in (col, row, h)))
        shape = col.shape
        codes = screen_pixels(self, col, row, h)
        c, r, hh = col.ravel(), row.ravel(), h.ravel()
        xrow, ycol = self.grid_from_pixel(np.where(codes == Failure.OK, c, 0.0), np.where(codes == Failure.OK, r, 0.0))
        sensor, rng, rdot = grid_to_r_rdot(self.meta, xrow, ycol)
        lon, lat, ok = self._on_contour(sensor, xrow, ycol, rng, rdot, np.where(codes == Failure.OK, hh, 0.0),
                                        codes == Failure.OK)
        codes[(codes == Failure.OK) & ~ok] = Failure.NO_CONVERGENCE
        lon, lat = settle_failures(self, codes, c, r, hh, lon, lat, on_failure)
        return lon.reshape(shape), lat.reshape(shape)

    def localise_on_dem(self, col, row, dem, tol_m: float = 1e-3, max_iter: int = 60, on_failure: str = "raise"):
        from ..sensor import localise_on_dem

        return localise_on_dem(self, col, row, dem, tol_m=tol_m, max_iter=max_iter, on_failure=on_failure)

    # --- scene to image ----------------------------------------------------------------------------------------
    def _residual(self, xrow, ycol, point):
        sensor, r, rdot = grid_to_r_rdot(self.meta, xrow, ycol)
        pr, prd = sensor.r_rdot(point)
        return r - pr, rdot - prd

    def project(self, lon, lat, h):
        """GDAL (col, row) of ground points (lon, lat degrees, h m); never fails (NaN where no solution)."""
        lon, lat, h = np.broadcast_arrays(*(np.asarray(v, np.float64) for v in (lon, lat, h)))
        shape = lon.shape
        m = self.meta
        s = np.stack(geodetic_to_ecef(lon.ravel(), lat.ravel(), h.ravel()), axis=-1)
        # start: the point moved along the slant plane normal into the image plane, in grid coordinates
        dist = _dot(m.scp_ecf - s, self._u_ipn) / float(self._u_spn @ self._u_ipn)
        d = s + dist[:, None] * self._u_spn - m.scp_ecf
        x, y = (self._plane_inv @ np.stack([d @ m.row_uvect, d @ m.col_uvect]))
        active = np.isfinite(x) & np.isfinite(y)
        for _ in range(_MAX_ITER):
            a = np.flatnonzero(active)
            if a.size == 0:
                break
            xa, ya, sa = x[a], y[a], s[a]
            f0 = np.stack(self._residual(xa, ya, sa), -1)
            fx = np.stack(self._residual(xa + _FD_STEP_M, ya, sa), -1)
            fy = np.stack(self._residual(xa, ya + _FD_STEP_M, sa), -1)
            j = np.stack([(fx - f0) / _FD_STEP_M, (fy - f0) / _FD_STEP_M], -1)
            with np.errstate(all="ignore"):
                step = np.linalg.solve(j, -f0[..., None])[..., 0]
            x[a] = xa + step[:, 0]
            y[a] = ya + step[:, 1]
            size = np.hypot(step[:, 0], step[:, 1])
            finished = ~(size >= _PROJECT_TOL_M)
            x[a[~np.isfinite(size)]] = np.nan
            active[a[finished]] = False
        x[active] = np.nan  # not converged
        col, row = self.pixel_from_grid(x, np.where(np.isfinite(x), y, np.nan))
        return col.reshape(shape), row.reshape(shape)


def read_sicd(path) -> SicdModel:
    """The :class:`SicdModel` of a SICD XML file or a SICD NITF (any version 1.1-1.5)."""
    path = Path(os.fspath(path))
    meta = read_sicd_file(path)
    return SicdModel(meta, name=path.name)
