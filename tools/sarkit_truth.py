"""NGA's sarkit as the independent truth of the SICD projection: run under a Python that has sarkit (numpy 2;
``build/sarkit-venv``, made by ``make sarkit-venv``), never imported by the plugin.

Reads a JSON request on stdin, writes a JSON answer on stdout::

    {"xml": "<path of a SICD XML>",
     "scene_ecf": [[x, y, z], ...],                 # -> "image_grid": [[xrow, ycol], ...]  (scene to image)
     "image_grid": [[xrow, ycol], ...], "hae": [h, ...],   # -> "ground_ecf": [[x, y, z], ...] (image to HAE)
     "nitf": "<path>", "pixels_npy": "<path>"}      # -> a SICD NITF of the XML and the complex pixels (.npy),
                                                     #    written by sarkit's NitfWriter; "schema_problems"

Points go to sarkit one at a time: sarkit 1.8.1's bistatic COA positions (``compute_coa_pos_vel``) take the
norm of the APC-to-GRP vectors of all points together (``np.linalg.norm`` without ``axis``), so with n points the
transmit and receive times are off by sqrt(n) times the light time; for one point it is right (it then gives the
transmit and receive times the files state in ``SCPCOA/Bistatic``).

Both of sarkit's iterations are run to tight thresholds (1e-9 m on the ground plane, 1e-9 m in height) so
that what is compared is the projection, not its stopping rule.  The answer also gives sarkit's version.
"""

from __future__ import annotations

import json
import sys


def main() -> int:
    import lxml.etree
    import numpy as np
    import sarkit
    import sarkit.sicd.projection as proj

    request = json.load(sys.stdin)
    meta = proj.MetadataParams.from_xml(lxml.etree.parse(request["xml"]))
    answer = {"sarkit": sarkit.__version__}
    if request.get("scene_ecf"):
        grids, deltas = [], []
        for point in np.asarray(request["scene_ecf"], float):
            grid, delta, _ = proj.scene_to_image(meta, point[None, :], delta_gp_s2i=1e-9, maxiter=100,
                                                 bistat_delta_gp_gpp=1e-9, bistat_maxiter=100)
            grids.append(grid[0].tolist())
            deltas.append(float(delta[0]))
        answer["image_grid"] = grids
        answer["scene_to_image_delta_m"] = deltas
    if request.get("image_grid"):
        grounds = []
        for grid, hae in zip(np.asarray(request["image_grid"], float), np.asarray(request["hae"], float)):
            sets = proj.compute_projection_sets(meta, grid[None, :])
            ground, _, _ = proj.r_rdot_to_constant_hae_surface(meta.LOOK, meta.SCP, sets, np.array([hae]),
                                                               delta_hae_max=1e-9, nlim=100,
                                                               bistat_delta_gp_gpp=1e-9, bistat_maxiter=100)
            grounds.append(ground[0].tolist())
        answer["ground_ecf"] = grounds
    if request.get("nitf"):
        import warnings

        import sarkit.sicd as sksicd

        sec = sksicd.NitfSecurityFields(clas="U")
        meta_nitf = sksicd.NitfMetadata(
            xmltree=lxml.etree.parse(request["xml"]),
            file_header_part=sksicd.NitfFileHeaderPart(ostaid="sarstereo", security=sec),
            im_subheader_part=sksicd.NitfImSubheaderPart(isorce="sarstereo simulator", security=sec),
            de_subheader_part=sksicd.NitfDeSubheaderPart(security=sec))
        pixels = np.load(request["pixels_npy"])
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            with open(request["nitf"], "wb") as fh, sksicd.NitfWriter(fh, meta_nitf) as writer:
                writer.write_image(pixels)
        answer["schema_problems"] = [str(w.message)[:2000] for w in caught if "SCHEMA" in str(w.message)]
    json.dump(answer, sys.stdout)
    return 0


if __name__ == "__main__":
    sys.exit(main())
