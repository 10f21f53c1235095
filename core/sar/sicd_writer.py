"""A zero-Doppler slant-range SAR geometry written as SICD (version 1.3.0, grid ``RGZERO``, INCA): what the
simulator delivers beside its generic JSON, so that the whole chain can run on a SICD.

The mapping (exact, not fitted, except the ARP polynomial):

* SICD rows are range, columns azimuth: the SICD image is the slant-range image transposed, SICD
  ``(row, col)`` = the geometry's ``(sample, line)`` indices, so GDAL ``(col, row)`` of the SICD raster is
  the geometry's GDAL ``(row, col)``;
* ``Grid/Row/SS`` the slant range spacing, ``RMA/INCA/R_CA_SCP`` the slant range of the SCP's sample:
  ``R_CA = R_CA_SCP + xrow`` is the geometry's range of a sample;
* ``TimeCAPoly`` and ``TimeCOAPoly`` the line times (linear in ``ycol``): the COA is the closest approach, so
  every pixel's contour is the zero-Doppler one (``Rdot = 0``);
* ``Position/ARPPoly`` a degree-7 least-squares polynomial of the orbit's positions and velocities over the
  collection and a margin (its deviations from the orbit's interpolation are computed and returned).

Times are seconds from ``Timeline/CollectStart``, which is the first line's time.
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from xml.sax.saxutils import escape

import numpy as np

from ..errors import InputError, OutputError
from ..geodesy import SPEED_OF_LIGHT, enu_basis, geodetic_to_ecef
from .orbit import format_utc

__all__ = ["ARP_DEGREE", "sicd_xml_from_geometry", "write_sicd"]

#: the degree of the ARP polynomial
ARP_DEGREE = 7


# Numbers are written as repr(float(...)), the shortest text that reads back exactly: numpy 2's repr of its own
# scalars is "np.float64(...)", so every number from an array goes through float() first.
def _coefs1(name: str, coefs, indent: str) -> str:
    rows = "".join(f'{indent}  <Coef exponent1="{k}">{float(c)!r}</Coef>\n' for k, c in enumerate(coefs))
    return f'{indent}<{name} order1="{len(coefs) - 1}">\n{rows}{indent}</{name}>\n'


def _coefs2(name: str, coefs: np.ndarray, indent: str) -> str:
    rows = "".join(f'{indent}  <Coef exponent1="{i}" exponent2="{j}">{float(coefs[i, j])!r}</Coef>\n'
                   for i in range(coefs.shape[0]) for j in range(coefs.shape[1]))
    return (f'{indent}<{name} order1="{coefs.shape[0] - 1}" order2="{coefs.shape[1] - 1}">\n{rows}'
            f'{indent}</{name}>\n')


def _xyz(name: str, v, indent: str) -> str:
    return (f"{indent}<{name}><X>{float(v[0])!r}</X><Y>{float(v[1])!r}</Y><Z>{float(v[2])!r}</Z></{name}>\n")


def _unit(v):
    return v / np.linalg.norm(v)


def sicd_xml_from_geometry(geometry, scp_height: float = 0.0, collector: str = "sarstereo simulator",
                           core_name: str = "simulated") -> tuple[str, dict]:
    """The SICD XML of a zero-Doppler slant-range :class:`~.geometry.SarGeometry`.

    Args:
        geometry: a slant-range, zero-Doppler geometry without a bistatic residual.
        scp_height: ellipsoidal height (m) of the scene centre point, localised at the image's centre pixel.
    Returns:
        (the XML text, a dict with ``arp_fit_max_m`` and ``arp_velocity_fit_max_m_s``: the ARP polynomial's
        largest deviations from the orbit's positions and velocities).
    Raises:
        InputError: a ground-range, Doppler-centroid or bistatic-residual geometry (not written as RGZERO here).
    """
    g = geometry
    scp_height = float(scp_height)
    if g.kind != "slant" or not g.is_zero_doppler or g.bistatic_reference_time is not None:
        raise InputError("Only a zero-Doppler slant-range geometry is written as a SICD (RGZERO).")
    n_lines, n_samples = g.n_lines, g.n_samples
    li = g.line_interval
    t0 = g.first_line_seconds  # orbit seconds of the first line = SICD time 0
    duration = (n_lines - 1) * li
    # the ARP polynomial, fitted to the orbit over the collection (plus 5 % each side) in SICD time
    # positions and velocities both: the zero-Doppler condition uses the velocity, so a polynomial that matched
    # the positions alone would shift every line's time by its velocity error (7e-7 m/s: 7 ns)
    ts = np.linspace(-0.05 * duration - li, 1.05 * duration + li, 201)
    pos, vel, _ = g.orbit.interpolate(t0 + ts)
    scale = max(abs(ts[0]), abs(ts[-1]))
    k = np.arange(ARP_DEGREE + 1)
    vander = np.vander(ts / scale, ARP_DEGREE + 1, increasing=True)
    dvander = np.zeros_like(vander)
    dvander[:, 1:] = vander[:, :-1] * k[1:]  # d/d(t/scale); times 1/scale: velocity; weighted by scale: metres
    coef_scaled, *_ = np.linalg.lstsq(np.vstack([vander, dvander]), np.vstack([pos, vel * scale]), rcond=None)
    arp = coef_scaled / (scale ** k)[:, None]  # (degree + 1, 3), coefficients of t^k
    arp_fit = float(np.max(np.linalg.norm(vander @ coef_scaled - pos, axis=1)))
    arp_vel_fit = float(np.max(np.linalg.norm(dvander @ coef_scaled / scale - vel, axis=1)))

    # the SCP: the centre sample and line, localised at scp_height
    scp_row, scp_col = n_samples // 2, n_lines // 2   # SICD (row = sample, col = line) indices
    lon, lat = g.localise(scp_row + 0.5, scp_col + 0.5, scp_height)
    scp = np.array(geodetic_to_ecef(float(lon), float(lat), scp_height), np.float64)
    t_scp = scp_col * li
    arp_scp = np.polynomial.polynomial.polyval(t_scp, arp)
    der = np.polynomial.polynomial.polyder(arp)
    varp_scp = np.polynomial.polynomial.polyval(t_scp, der)
    aarp_scp = np.polynomial.polynomial.polyval(t_scp, np.polynomial.polynomial.polyder(der))
    r_scp = g.near_slant_range + scp_row * g.slant_range_spacing
    u_row = _unit(scp - arp_scp)                                  # range: away from the sensor
    u_col = _unit(varp_scp - (varp_scp @ u_row) * u_row)          # azimuth: with the sensor's motion
    col_ss = float(np.linalg.norm(varp_scp)) * li * float(np.linalg.norm(scp)) / float(np.linalg.norm(arp_scp))
    row_ss = g.slant_range_spacing
    # TimeCAPoly / TimeCOAPoly: t = t_scp + ycol * li / col_ss
    rate = li / col_ss
    time_coa = np.array([[t_scp, rate]])
    look = "L" if g.look_side == "left" else "R"

    _, _, up = enu_basis(float(lon), float(lat))
    los = _unit(arp_scp - scp)
    graze = math.degrees(math.asin(float(los @ up)))
    ground_range = float(np.linalg.norm(arp_scp - scp)) * math.cos(math.radians(graze))
    dca = math.degrees(math.acos(float(_unit(varp_scp) @ -los)))
    east, north, _ = enu_basis(float(lon), float(lat))
    ground_los = los - (los @ up) * up
    azim = math.degrees(math.atan2(float(ground_los @ east), float(ground_los @ north))) % 360.0
    spn = (1 if look == "L" else -1) * np.cross(arp_scp - scp, varp_scp)
    twist = slope = layover = 0.0
    slope = math.degrees(math.acos(min(1.0, abs(float(_unit(spn) @ up)))))
    freq = SPEED_OF_LIGHT / g.wavelength
    k_row = 2.0 / g.wavelength
    corners = []
    for c, r in ((0, 0), (0, n_lines), (n_samples, n_lines), (n_samples, 0)):  # SICD's (first row, first col) ..
        clon, clat = g.localise(c, r, scp_height)
        corners.append((float(clat), float(clon)))
    collect_start = format_utc(g.orbit.utc(t0))
    i = "    "
    xml = [
        '<?xml version="1.0" encoding="UTF-8"?>\n<SICD xmlns="urn:SICD:1.3.0">\n',
        f"  <CollectionInfo>\n{i}<CollectorName>{escape(collector)}</CollectorName>\n"
        f"{i}<CoreName>{escape(core_name)}</CoreName>\n{i}<CollectType>MONOSTATIC</CollectType>\n"
        f"{i}<RadarMode><ModeType>STRIPMAP</ModeType></RadarMode>\n{i}<Classification>UNCLASSIFIED</Classification>\n"
        "  </CollectionInfo>\n",
        f"  <ImageCreation>\n{i}<Application>sarstereo simulator</Application>\n"
        f"{i}<DateTime>{collect_start}</DateTime>\n  </ImageCreation>\n",
        f"  <ImageData>\n{i}<PixelType>RE32F_IM32F</PixelType>\n{i}<NumRows>{n_samples}</NumRows>\n"
        f"{i}<NumCols>{n_lines}</NumCols>\n{i}<FirstRow>0</FirstRow>\n{i}<FirstCol>0</FirstCol>\n"
        f"{i}<FullImage><NumRows>{n_samples}</NumRows><NumCols>{n_lines}</NumCols></FullImage>\n"
        f"{i}<SCPPixel><Row>{scp_row}</Row><Col>{scp_col}</Col></SCPPixel>\n"
        f"{i}<ValidData size=\"4\">\n"
        + "".join(f'{i}  <Vertex index="{k + 1}"><Row>{rr}</Row><Col>{cc}</Col></Vertex>\n' for k, (rr, cc) in
                  enumerate(((0, 0), (0, n_lines - 1), (n_samples - 1, n_lines - 1), (n_samples - 1, 0))))
        + f"{i}</ValidData>\n  </ImageData>\n",
        f"  <GeoData>\n{i}<EarthModel>WGS_84</EarthModel>\n{i}<SCP>\n" + _xyz("ECF", scp, i + "  ")
        + f"{i}  <LLH><Lat>{float(lat)!r}</Lat><Lon>{float(lon)!r}</Lon><HAE>{float(scp_height)!r}</HAE></LLH>\n"
        f"{i}</SCP>\n{i}<ImageCorners>\n"
        + "".join(f'{i}  <ICP index="{k}"><Lat>{la!r}</Lat><Lon>{lo!r}</Lon></ICP>\n'
                  for k, (la, lo) in zip(("1:FRFC", "2:FRLC", "3:LRLC", "4:LRFC"), corners))
        + f"{i}</ImageCorners>\n  </GeoData>\n",
        f"  <Grid>\n{i}<ImagePlane>SLANT</ImagePlane>\n{i}<Type>RGZERO</Type>\n"
        + _coefs2("TimeCOAPoly", time_coa, i)
        + f"{i}<Row>\n" + _xyz("UVectECF", u_row, i + "  ")
        + f"{i}  <SS>{row_ss!r}</SS>\n{i}  <ImpRespWid>{1.2 * row_ss!r}</ImpRespWid>\n{i}  <Sgn>-1</Sgn>\n"
        f"{i}  <ImpRespBW>{0.886 / (1.2 * row_ss)!r}</ImpRespBW>\n{i}  <KCtr>{k_row!r}</KCtr>\n"
        f"{i}  <DeltaK1>{-0.5 / row_ss!r}</DeltaK1>\n{i}  <DeltaK2>{0.5 / row_ss!r}</DeltaK2>\n{i}</Row>\n"
        f"{i}<Col>\n" + _xyz("UVectECF", u_col, i + "  ")
        + f"{i}  <SS>{col_ss!r}</SS>\n{i}  <ImpRespWid>{1.2 * col_ss!r}</ImpRespWid>\n{i}  <Sgn>-1</Sgn>\n"
        f"{i}  <ImpRespBW>{0.886 / (1.2 * col_ss)!r}</ImpRespBW>\n{i}  <KCtr>0.0</KCtr>\n"
        f"{i}  <DeltaK1>{-0.5 / col_ss!r}</DeltaK1>\n{i}  <DeltaK2>{0.5 / col_ss!r}</DeltaK2>\n{i}</Col>\n"
        "  </Grid>\n",
        f"  <Timeline>\n{i}<CollectStart>{collect_start}</CollectStart>\n"
        f"{i}<CollectDuration>{duration!r}</CollectDuration>\n  </Timeline>\n",
        f"  <Position>\n{i}<ARPPoly>\n" + _coefs1("X", arp[:, 0], i + "  ") + _coefs1("Y", arp[:, 1], i + "  ")
        + _coefs1("Z", arp[:, 2], i + "  ") + f"{i}</ARPPoly>\n  </Position>\n",
        f"  <RadarCollection>\n{i}<TxFrequency><Min>{0.97 * freq!r}</Min><Max>{1.03 * freq!r}</Max></TxFrequency>\n"
        f"{i}<TxPolarization>V</TxPolarization>\n"
        f'{i}<RcvChannels size="1"><ChanParameters index="1"><TxRcvPolarization>V:V</TxRcvPolarization>'
        "</ChanParameters></RcvChannels>\n  </RadarCollection>\n",
        f"  <ImageFormation>\n{i}<RcvChanProc><NumChanProc>1</NumChanProc><ChanIndex>1</ChanIndex></RcvChanProc>\n"
        f"{i}<TxRcvPolarizationProc>V:V</TxRcvPolarizationProc>\n"
        f"{i}<TStartProc>0.0</TStartProc>\n{i}<TEndProc>{duration!r}</TEndProc>\n"
        f"{i}<TxFrequencyProc><MinProc>{0.97 * freq!r}</MinProc><MaxProc>{1.03 * freq!r}</MaxProc></TxFrequencyProc>\n"
        f"{i}<ImageFormAlgo>RMA</ImageFormAlgo>\n{i}<STBeamComp>NO</STBeamComp>\n"
        f"{i}<ImageBeamComp>NO</ImageBeamComp>\n{i}<AzAutofocus>NO</AzAutofocus>\n"
        f"{i}<RgAutofocus>NO</RgAutofocus>\n  </ImageFormation>\n",
        f"  <SCPCOA>\n{i}<SCPTime>{t_scp!r}</SCPTime>\n" + _xyz("ARPPos", arp_scp, i) + _xyz("ARPVel", varp_scp, i)
        + _xyz("ARPAcc", aarp_scp, i)
        + f"{i}<SideOfTrack>{look}</SideOfTrack>\n"
        f"{i}<SlantRange>{float(np.linalg.norm(arp_scp - scp))!r}</SlantRange>\n"
        f"{i}<GroundRange>{ground_range!r}</GroundRange>\n{i}<DopplerConeAng>{dca!r}</DopplerConeAng>\n"
        f"{i}<GrazeAng>{graze!r}</GrazeAng>\n{i}<IncidenceAng>{90.0 - graze!r}</IncidenceAng>\n"
        f"{i}<TwistAng>{twist!r}</TwistAng>\n{i}<SlopeAng>{slope!r}</SlopeAng>\n{i}<AzimAng>{azim!r}</AzimAng>\n"
        f"{i}<LayoverAng>{layover!r}</LayoverAng>\n  </SCPCOA>\n",
        f"  <RMA>\n{i}<RMAlgoType>OMEGA_K</RMAlgoType>\n{i}<ImageType>INCA</ImageType>\n{i}<INCA>\n"
        + _coefs1("TimeCAPoly", [t_scp, rate], i + "  ")
        + f"{i}  <R_CA_SCP>{r_scp!r}</R_CA_SCP>\n{i}  <FreqZero>{freq!r}</FreqZero>\n"
        + _coefs2("DRateSFPoly", np.array([[1.0]]), i + "  ")
        + f"{i}</INCA>\n  </RMA>\n",
        "</SICD>\n",
    ]
    return "".join(xml), {"arp_fit_max_m": arp_fit, "arp_velocity_fit_max_m_s": arp_vel_fit}


def write_sicd(geometry, amplitude: np.ndarray, xml_path, raster_path, scp_height: float = 0.0) -> dict:
    """Write a slant-range image (lines x samples, amplitude) and its geometry as a SICD: the XML and beside it a
    complex GeoTIFF in SICD order (rows = range samples, columns = azimuth lines; zero phase).  Both are written
    under temporary names and renamed when complete.  Returns the writer's figures (``arp_fit_max_m``)."""
    from ..io.display import PIXEL_ORDER_KEY, SICD_ORDER
    from ..io.raster import write_geotiff

    amplitude = np.asarray(amplitude)
    if amplitude.shape != (geometry.n_lines, geometry.n_samples):
        raise InputError(f"The image is {amplitude.shape[1]} x {amplitude.shape[0]} pixels but the geometry "
                         f"describes {geometry.n_samples} x {geometry.n_lines}.")
    text, figures = sicd_xml_from_geometry(geometry, float(scp_height))
    xml_path, raster_path = Path(os.fspath(xml_path)), Path(os.fspath(raster_path))
    write_geotiff(raster_path, np.ascontiguousarray(amplitude.T).astype(np.complex64), nodata=None,
                  metadata={"SARSTEREO_CONTENT": "simulated SAR, complex (zero phase), SICD order: rows are range "
                            "samples, columns azimuth lines", "SARSTEREO_METADATA": xml_path.name,
                            PIXEL_ORDER_KEY: SICD_ORDER})
    tmp = xml_path.with_name(xml_path.name + ".partial-write")
    try:
        tmp.write_text(text, encoding="utf-8")
        os.replace(tmp, xml_path)
    except OSError as err:
        tmp.unlink(missing_ok=True)
        raise OutputError(f"Cannot write {xml_path}: {err.strerror}.", "Choose a writable folder.") from err
    return figures
