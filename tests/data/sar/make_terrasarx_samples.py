"""Generate the synthetic TerraSAR-X level-1b samples and their truth (run by hand; output is committed).

No real TerraSAR-X product is available to the tests, so these samples were
built from the product format specification (TerraSAR-X Level 1b Product
Format Specification, TX-GS-DD-3307) as described by the public readers that
follow it (ISCE2 ``TerraSARX.py``, OTB/ossim ``ossimTerraSarXSarSensorModel``,
SNAP ``TerraSarXProductDirectory``, sarpy ``terrasar.py``): element names,
nesting, units and the meaning of rowSpacing (along a row = range) and
columnSpacing (along a column = azimuth).

The geometry is simulated independently of the plugin's code: an analytic
circular orbit seen from the rotating Earth (exact positions and velocities at
any time), PROJ for geodetic <-> ECEF, and scipy root finders for the range and
zero-Doppler equations.  For chosen image coordinates (GDAL convention, pixel
centres at i + 0.5) and heights, the ground points are found from the exact
orbit; ``tsx_synthetic_truth.json`` lists them, so that a reader of the XML
must project each ground point onto its image coordinates.

Usage::

    PROJ_DATA=/usr/share/proj .venv/bin/python tests/data/sar/make_terrasarx_samples.py
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pyproj
from scipy.optimize import brentq, fsolve

HERE = Path(__file__).resolve().parent
C = 299792458.0
GM = 3.986004418e14
OMEGA_E = 7.292115e-5
A_WGS84 = 6378137.0

EPOCH = np.datetime64("2021-06-15T05:30:00.000000", "ns")   # orbit reference (node crossing)
ALTITUDE = 514.8e3
INCLINATION = math.radians(97.44)
NODE_LON = math.radians(8.0)
U0 = math.radians(52.0)          # argument of latitude at the epoch (northern mid-latitudes)
FREQUENCY = 9.65e9
TO_ECEF = pyproj.Transformer.from_crs(4979, 4978, always_xy=True)
TO_GEO = pyproj.Transformer.from_crs(4978, 4979, always_xy=True)


def state(t):
    """Exact ECEF position and velocity of the circular orbit at t (s since EPOCH)."""
    r = A_WGS84 + ALTITUDE
    n = math.sqrt(GM / r**3)
    u = U0 + n * t
    ci, si, cn, sn = math.cos(INCLINATION), math.sin(INCLINATION), math.cos(NODE_LON), math.sin(NODE_LON)
    p_hat = np.array([cn, sn, 0.0])
    q_hat = np.array([-ci * sn, ci * cn, si])
    r_in = r * (math.cos(u) * p_hat + math.sin(u) * q_hat)
    v_in = r * n * (-math.sin(u) * p_hat + math.cos(u) * q_hat)
    th = OMEGA_E * t
    rot = np.array([[math.cos(th), math.sin(th), 0.0], [-math.sin(th), math.cos(th), 0.0], [0.0, 0.0, 1.0]])
    pos = rot @ r_in
    vel = rot @ v_in - np.cross([0.0, 0.0, OMEGA_E], pos)
    return pos, vel


def iso(t_seconds: float, digits: int = 6) -> str:
    ns = int(round(t_seconds * 1e9))
    text = str(EPOCH + np.timedelta64(ns, "ns"))  # 9 fractional digits
    date, frac = text.split(".")
    return f"{date}.{frac[:digits]}Z"


def target_at(t: float, slant_range: float, h: float, right: bool = True):
    """Ground point (lon, lat) at zero-Doppler time t, slant range, height h (independent solver)."""
    pos, vel = state(t)
    # start: a point about 35 degrees off nadir on the look side
    up = pos / np.linalg.norm(pos)
    side = np.cross(vel, up)
    side /= np.linalg.norm(side)
    guess = pos - up * ALTITUDE + (1 if right else -1) * side * ALTITUDE * 0.7
    glon, glat, _ = TO_GEO.transform(*guess)

    def eqs(x):
        xyz = np.array(TO_ECEF.transform(x[0], x[1], h))
        d = xyz - pos
        return [np.linalg.norm(d) - slant_range, float(vel @ d) / np.linalg.norm(vel)]

    sol = fsolve(eqs, [glon, glat], xtol=1e-13)
    for _ in range(3):  # polish (fsolve stops at its relative tolerance)
        sol = fsolve(eqs, sol, xtol=1e-13)
    assert max(abs(v) for v in eqs(sol)) < 1e-6, eqs(sol)
    return float(sol[0]), float(sol[1])


def zero_doppler(lon, lat, h, t_lo, t_hi):
    xyz = np.array(TO_ECEF.transform(lon, lat, h))

    def f(t):
        p, v = state(t)
        return float(v @ (xyz - p))

    t = brentq(f, t_lo, t_hi, xtol=1e-13, rtol=1e-15)
    p, _ = state(t)
    return t, float(np.linalg.norm(xyz - p))


def state_vectors_xml(t0: float, t1: float, step: float) -> str:
    rows = []
    times = np.arange(t0, t1 + 0.5 * step, step)
    for k, t in enumerate(times):
        p, v = state(t)
        rows.append(
            f'      <stateVec maneuver="NO" num="{k + 1}" qualInd="1">\n'
            f"        <timeUTC>{iso(t)}</timeUTC>\n"
            f'        <posX>{p[0]!r}</posX>\n        <posY>{p[1]!r}</posY>\n        <posZ>{p[2]!r}</posZ>\n'
            f'        <velX>{v[0]!r}</velX>\n        <velY>{v[1]!r}</velY>\n        <velZ>{v[2]!r}</velZ>\n'
            "      </stateVec>")
    header = (
        "      <orbitHeader>\n"
        "        <generationSystem version=\"synthetic\">make_terrasarx_samples.py</generationSystem>\n"
        "        <sensor>SINGLE</sensor>\n        <accuracy>SCIE</accuracy>\n"
        "        <stateVectorRefFrame>WGS84</stateVectorRefFrame>\n"
        "        <stateVectorRefTime>UTC</stateVectorRefTime>\n"
        "        <stateVecFormat>POSITION_VELOCITY</stateVecFormat>\n"
        f"        <numStateVectors>{len(times)}</numStateVectors>\n"
        f"        <firstStateTime><firstStateTimeUTC>{iso(times[0])}</firstStateTimeUTC></firstStateTime>\n"
        f"        <lastStateTime><lastStateTimeUTC>{iso(times[-1])}</lastStateTimeUTC></lastStateTime>\n"
        "        <dataGapIndicator>NO</dataGapIndicator>\n"
        "        <interpolationMethod>POLYNOMIAL</interpolationMethod>\n"
        "      </orbitHeader>\n")
    return header + "\n".join(rows)


def corner_xml(name, lon, lat, row, col, tau, inc):
    return (f"      <{name}>\n        <refRow>{row}</refRow>\n        <refColumn>{col}</refColumn>\n"
            f"        <lat>{lat!r}</lat>\n        <lon>{lon!r}</lon>\n        <rangeTime>{tau!r}</rangeTime>\n"
            f"        <incidenceAngle>{inc:.6f}</incidenceAngle>\n      </{name}>")


def make(variant: str):
    start = 12.345678                       # s since EPOCH, a whole number of microseconds
    if variant == "SSC":
        n_rows, n_cols = 15000, 12000
        prf = 3012.5                        # -> columnSpacing in s
        line_interval = float(repr(1.0 / prf))
        rsf = 109.8876e6
        row_spacing = float(repr(1.0 / rsf))
        stop = start + (n_rows - 1) * line_interval
    else:
        n_rows, n_cols = 8001, 9000
        line_interval = 6.25e-4             # (stop - start) / (rows - 1) exactly
        rsf = 109.8876e6
        ground_spacing = 2.75               # rowSpacing in m
        stop = start + (n_rows - 1) * line_interval
    start_text, stop_text = iso(start), iso(stop)
    start = float((np.datetime64(start_text[:-1], "ns") - EPOCH).astype(np.int64)) * 1e-9
    stop = float((np.datetime64(stop_text[:-1], "ns") - EPOCH).astype(np.int64)) * 1e-9
    first_pixel = float(repr(2.0 * 610e3 / C))
    scene_h = 250.0
    t_mid = 0.5 * (start + stop)
    s2g = None
    if variant == "SSC":
        last_pixel = first_pixel + (n_cols - 1) * row_spacing
    else:
        # ground range along the ellipsoid (geodesic from the first pixel) at scene height, mid-scene
        geod = pyproj.Geod(ellps="WGS84")
        taus = np.linspace(first_pixel, first_pixel + 2 * 32e3 / C, 25)
        pts = [target_at(t_mid, 0.5 * C * tau, scene_h) for tau in taus]
        gr = np.array([geod.inv(pts[0][0], pts[0][1], p[0], p[1])[2] for p in pts])
        ref = float(repr(0.5 * (taus[0] + taus[-1])))
        coefs = np.polynomial.polynomial.polyfit(taus - ref, gr, 5)
        s2g = (ref, [float(repr(c)) for c in coefs])

        def ground(tau):
            return float(np.polynomial.polynomial.polyval(tau - ref, s2g[1]))

        g_first = ground(first_pixel)
        last_pixel = brentq(lambda tau: ground(tau) - g_first - (n_cols - 1) * ground_spacing,
                            first_pixel, taus[-1] * 1.01, xtol=1e-18)

    def slant_of_col(col):
        if variant == "SSC":
            return 0.5 * C * (first_pixel + (col - 0.5) * row_spacing)
        target_gr = ground(first_pixel) + (col - 0.5) * ground_spacing
        tau = brentq(lambda x: ground(x) - target_gr, first_pixel - 1e-5, last_pixel + 1e-5, xtol=1e-20)
        return 0.5 * C * tau

    # truth: ground points at chosen image coordinates and heights
    rng = np.random.default_rng(20210615 if variant == "SSC" else 20210616)
    cols = np.concatenate([[0.5, n_cols - 0.5, 0.5, n_cols - 0.5, 0.5 * n_cols], rng.uniform(0, n_cols, 20)])
    rows = np.concatenate([[0.5, 0.5, n_rows - 0.5, n_rows - 0.5, 0.5 * n_rows], rng.uniform(0, n_rows, 20)])
    heights = np.concatenate([[0.0, 1000.0, -400.0, 8000.0, scene_h], rng.uniform(-400, 8000, 20)])
    points = []
    for col, row, h in zip(cols, rows, heights):
        t = start + (row - 0.5) * line_interval
        r = slant_of_col(col)
        lon, lat = target_at(t, r, h)
        # independent check: the zero-Doppler solve from the ground point returns t and r
        t2, r2 = zero_doppler(lon, lat, h, t - 1.0, t + 1.0)
        assert abs(t2 - t) < 1e-9 and abs(r2 - r) < 1e-5, (t2 - t, r2 - r)
        points.append({"lon": lon, "lat": lat, "h": float(h), "col": float(col), "row": float(row)})

    def corner(row, col):
        t = start + (row - 1) * line_interval
        r = slant_of_col(col - 0.5)
        lon, lat = target_at(t, r, scene_h)
        xyz = np.array(TO_ECEF.transform(lon, lat, scene_h))
        p, _ = state(t)
        los = (p - xyz) / np.linalg.norm(p - xyz)
        up = np.array([math.cos(math.radians(lat)) * math.cos(math.radians(lon)),
                       math.cos(math.radians(lat)) * math.sin(math.radians(lon)), math.sin(math.radians(lat))])
        return lon, lat, 2 * r / C, math.degrees(math.acos(float(los @ up)))

    cc = corner((n_rows + 1) // 2, (n_cols + 1) // 2)
    corners = [corner(1, 1), corner(1, n_cols), corner(n_rows, 1), corner(n_rows, n_cols)]
    corner_rc = [(1, 1), (1, n_cols), (n_rows, 1), (n_rows, n_cols)]
    t_vec0 = math.floor((start - 60) / 10) * 10
    t_vec1 = math.ceil((stop + 60) / 10) * 10
    product_type = "SSC______SM_S_SRA" if variant == "SSC" else "MGD_SE___SM_S_SRA"
    raster_units = "s" if variant == "SSC" else "m"
    row_sp = repr(row_spacing) if variant == "SSC" else repr(ground_spacing)
    col_sp = repr(line_interval) if variant == "SSC" else repr(2.4)
    projection = "SLANTRANGE" if variant == "SSC" else "GROUNDRANGE"
    if variant == "SSC":
        specific = (
            "  <productSpecific>\n    <complexImageInfo>\n"
            f"      <commonPRF>{prf!r}</commonPRF>\n      <commonRSF>{rsf!r}</commonRSF>\n"
            "      <slantRangeResolution>1.17</slantRangeResolution>\n"
            "      <projectedSpacingAzimuth>2.39</projectedSpacingAzimuth>\n"
            "      <projectedSpacingRange><groundNear>2.61</groundNear><groundFar>2.27</groundFar>"
            f"<slantRange>{0.5 * C * row_spacing!r}</slantRange></projectedSpacingRange>\n"
            "      <imageCoordinateType>ZERODOPPLER</imageCoordinateType>\n"
            "      <imageDataStartWith>EARLYAZNEARRG</imageDataStartWith>\n"
            "      <quicklookDataStartWith>NEARRGEARLYAZ</quicklookDataStartWith>\n"
            "    </complexImageInfo>\n  </productSpecific>\n")
    else:
        ref, coefs = s2g
        coef_xml = "\n".join(f'        <coefficient exponent="{i}">{c!r}</coefficient>' for i, c in enumerate(coefs))
        specific = (
            "  <productSpecific>\n    <projectedImageInfo>\n"
            "      <mappingGridInfo><gridReferenceTime>"
            f"<tReferenceTimeUTC>{start_text}</tReferenceTimeUTC></gridReferenceTime></mappingGridInfo>\n"
            "      <slantToGroundRangeProjection>\n"
            f"        <validityRangeMin>{first_pixel!r}</validityRangeMin>\n"
            f"        <validityRangeMax>{last_pixel!r}</validityRangeMax>\n"
            f"        <referencePoint>{ref!r}</referencePoint>\n"
            f"        <polynomialDegree>{len(coefs) - 1}</polynomialDegree>\n{coef_xml}\n"
            "      </slantToGroundRangeProjection>\n"
            "    </projectedImageInfo>\n  </productSpecific>\n")
    corner_text = "\n".join(corner_xml("sceneCornerCoord", c[0], c[1], rc[0], rc[1], c[2], c[3])
                            for c, rc in zip(corners, corner_rc))
    xml = f"""<?xml version="1.0" encoding="UTF-8"?>
<!-- SYNTHETIC sample built from the TerraSAR-X Level 1b Product Format Specification (TX-GS-DD-3307)
     by tests/data/sar/make_terrasarx_samples.py; not a real product. -->
<level1Product xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <generalHeader fileName="synthetic_{variant}.xml" fileVersion="1.0" status="SYNTHETIC">
    <itemName>LEVEL 1B PRODUCT</itemName>
    <mission>TSX-1</mission>
    <source>SYNTHETIC</source>
    <destination>tests</destination>
    <generationSystem version="synthetic">make_terrasarx_samples.py</generationSystem>
    <generationTime>2021-06-15T12:00:00.000000Z</generationTime>
    <referenceDocument>TX-GS-DD-3307</referenceDocument>
  </generalHeader>
  <productComponents>
    <imageData layerIndex="1">
      <polLayer>HH</polLayer>
      <file><location><host>.</host><path>IMAGEDATA</path>
        <filename>IMAGE_HH_SRA_strip_005.{"cos" if variant == "SSC" else "tif"}</filename></location></file>
    </imageData>
  </productComponents>
  <productInfo>
    <generationInfo><level1ProcessingFacility>SYNTHETIC</level1ProcessingFacility></generationInfo>
    <missionInfo>
      <mission>TSX-1</mission><orbitPhase>1</orbitPhase><orbitCycle>200</orbitCycle><absOrbit>62000</absOrbit>
      <relOrbit>42</relOrbit><numOrbitsInCycle>167</numOrbitsInCycle><orbitDirection>DESCENDING</orbitDirection>
    </missionInfo>
    <acquisitionInfo>
      <sensor>SAR</sensor><imagingMode>SM</imagingMode><lookDirection>RIGHT</lookDirection>
      <polarisationMode>SINGLE</polarisationMode><polarisationList><polLayer>HH</polLayer></polarisationList>
      <elevationBeamConfiguration>strip_005</elevationBeamConfiguration>
    </acquisitionInfo>
    <productVariantInfo>
      <productType>{product_type}</productType><productVariant>{variant}</productVariant>
      <projection>{projection}</projection><resolutionVariant>SE</resolutionVariant>
      <radiometricCorrection>CALIBRATED</radiometricCorrection>
    </productVariantInfo>
    <imageDataInfo>
      <pixelValueID>{"COMPLEX" if variant == "SSC" else "RADAR BRIGHTNESS"}</pixelValueID>
      <imageRaster>
        <numberOfRows>{n_rows}</numberOfRows>
        <numberOfColumns>{n_cols}</numberOfColumns>
        <rowSpacing units="{raster_units}">{row_sp}</rowSpacing>
        <columnSpacing units="{raster_units}">{col_sp}</columnSpacing>
        <groundRangeResolution>2.9</groundRangeResolution>
        <azimuthResolution>3.3</azimuthResolution>
        <azimuthLooks>1.0</azimuthLooks>
        <rangeLooks>1.0</rangeLooks>
      </imageRaster>
      <imageDataFormat>{"COSAR" if variant == "SSC" else "GEOTIFF"}</imageDataFormat>
      <imageDataDepth>{16 if variant == "SSC" else 16}</imageDataDepth>
    </imageDataInfo>
    <sceneInfo>
      <sceneID>synthetic-{variant}</sceneID>
      <start><timeUTC>{start_text}</timeUTC></start>
      <stop><timeUTC>{stop_text}</timeUTC></stop>
      <rangeTime><firstPixel>{first_pixel!r}</firstPixel><lastPixel>{last_pixel!r}</lastPixel></rangeTime>
      <sceneCenterCoord>
        <refRow>{(n_rows + 1) // 2}</refRow><refColumn>{(n_cols + 1) // 2}</refColumn>
        <lat>{cc[1]!r}</lat><lon>{cc[0]!r}</lon>
        <azimuthTimeUTC>{iso(start + ((n_rows + 1) // 2 - 1) * line_interval)}</azimuthTimeUTC>
        <rangeTime>{cc[2]!r}</rangeTime><incidenceAngle>{cc[3]:.6f}</incidenceAngle>
      </sceneCenterCoord>
{corner_text}
      <sceneAverageHeight>{scene_h}</sceneAverageHeight>
    </sceneInfo>
  </productInfo>
{specific}  <platform>
    <orbit>
{state_vectors_xml(t_vec0, t_vec1, 10.0)}
    </orbit>
  </platform>
  <instrument>
    <radarParameters><centerFrequency>{FREQUENCY!r}</centerFrequency></radarParameters>
    <settings>
      <polLayer>HH</polLayer><beamID>strip_005</beamID><RSF>{rsf!r}</RSF><rxBandwidth>150000000.0</rxBandwidth>
      <settingRecord><PRF>3012.5</PRF><echowindowPosition>0</echowindowPosition><echowindowLength>20000</echowindowLength></settingRecord>
    </settings>
  </instrument>
  <processing>
    <doppler>
      <dopplerCentroid layerIndex="1">
        <polLayer>HH</polLayer>
        <numberOfDopplerRecords>1</numberOfDopplerRecords>
        <dopplerEstimate>
          <timeUTC>{iso(t_mid)}</timeUTC>
          <dopplerAtMidRange>35.0</dopplerAtMidRange>
          <combinedDoppler>
            <validityRangeMin>{first_pixel!r}</validityRangeMin><validityRangeMax>{last_pixel!r}</validityRangeMax>
            <referencePoint>{0.5 * (first_pixel + last_pixel)!r}</referencePoint>
            <polynomialDegree>1</polynomialDegree>
            <coefficient exponent="0">35.0</coefficient>
            <coefficient exponent="1">-2500000.0</coefficient>
          </combinedDoppler>
        </dopplerEstimate>
      </dopplerCentroid>
    </doppler>
  </processing>
</level1Product>
"""
    name = f"tsx_{variant.lower()}_synthetic.xml"
    (HERE / name).write_text(xml, encoding="utf-8")
    return name, points


def main():
    truth = {"description": "Ground points (lon, lat deg WGS84, h m ellipsoidal) of the synthetic TerraSAR-X "
                            "samples and their exact image coordinates (GDAL convention), from the analytic "
                            "orbit of make_terrasarx_samples.py.",
             "products": {}}
    for variant in ("SSC", "MGD"):
        name, points = make(variant)
        truth["products"][name] = points
    (HERE / "tsx_synthetic_truth.json").write_text(json.dumps(truth, indent=1) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()
