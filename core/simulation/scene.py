"""The simulator's digital surface model: terrain, streets, buildings, trees.

A scene is a DSM on a UTM grid (metres, ellipsoidal heights) with per-cell
material labels and an albedo texture, plus the list of buildings (for tie
points on roof corners and for tests).  Generation is deterministic for a seed.

Materials (:data:`MATERIALS`): ground (grass, fields), road, flat roof, gable
roof, tree.  The albedo texture ``tau`` in [0, 1] is shared by both sensors;
each maps it through its own non-linear radiometric relation.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["MATERIALS", "Building", "Scene", "generate_scene", "scene_from_dsm"]

MATERIALS = {"ground": 0, "road": 1, "roof": 2, "gable": 3, "tree": 4}


@dataclass
class Building:
    """One building: footprint corners (E, N in the scene's UTM zone), heights (m, ellipsoidal)."""

    corners_en: np.ndarray  # (k, 2), counter-clockwise
    base_m: float
    roof_m: float
    gable: bool = False
    ridge_m: float = 0.0


@dataclass
class Scene:
    """A DSM on a north-up UTM grid.

    ``dsm[i, j]`` is the height (m, WGS84 ellipsoidal) of the cell whose centre is at
    easting ``x0 + (j + 0.5) * res``, northing ``y0 - (i + 0.5) * res`` (GDAL
    geotransform ``(x0, res, 0, y0, 0, -res)``).
    """

    dsm: np.ndarray
    terrain: np.ndarray
    material: np.ndarray
    albedo: np.ndarray
    x0: float
    y0: float
    res: float
    epsg: int
    buildings: list[Building] = field(default_factory=list)
    seed: int = 0
    description: str = ""

    @property
    def shape(self) -> tuple[int, int]:
        return self.dsm.shape

    @property
    def geotransform(self) -> tuple[float, float, float, float, float, float]:
        return (self.x0, self.res, 0.0, self.y0, 0.0, -self.res)

    def cell_centres(self):
        """Easting and northing (m) of every cell centre, arrays of the DSM's shape."""
        rows, cols = self.dsm.shape
        e = self.x0 + (np.arange(cols) + 0.5) * self.res
        n = self.y0 - (np.arange(rows) + 0.5) * self.res
        return np.meshgrid(e, n)

    def height_at(self, e, n):
        """DSM height (m) at easting/northing, nearest cell (NaN outside)."""
        e, n = np.asarray(e, np.float64), np.asarray(n, np.float64)
        j = np.floor((e - self.x0) / self.res).astype(np.int64)
        i = np.floor((self.y0 - n) / self.res).astype(np.int64)
        rows, cols = self.dsm.shape
        ok = (i >= 0) & (i < rows) & (j >= 0) & (j < cols)
        out = np.full(e.shape, np.nan)
        out[ok] = self.dsm[i[ok], j[ok]]
        return out

    @property
    def centre_en(self) -> tuple[float, float]:
        rows, cols = self.dsm.shape
        return self.x0 + 0.5 * cols * self.res, self.y0 - 0.5 * rows * self.res


def _smooth_noise(rng, shape, scale_px, octaves=3):
    """Smooth random field with unit standard deviation and a correlation length of ~scale_px.

    Noise on a coarse grid (one node per ``scale_px / 2``) is interpolated bicubically
    to the full grid: fast for any correlation length.
    """
    import cv2

    rows, cols = shape
    field_ = np.zeros(shape)
    for k in range(octaves):
        step = max(scale_px / (2 ** k) / 2.0, 1.0)
        coarse = rng.standard_normal((int(np.ceil(rows / step)) + 3, int(np.ceil(cols / step)) + 3))
        layer = cv2.resize(coarse, (int(round(coarse.shape[1] * step)), int(round(coarse.shape[0] * step))),
                           interpolation=cv2.INTER_CUBIC)[:rows, :cols]
        layer = layer - layer.mean()
        layer /= layer.std() or 1.0
        field_ += layer / (2 ** k)
    return field_ / (field_.std() or 1.0)


def _rotated_rect(cx, cy, half_w, half_h, angle):
    c, s = np.cos(angle), np.sin(angle)
    pts = np.array([[-half_w, -half_h], [half_w, -half_h], [half_w, half_h], [-half_w, half_h]])
    return np.column_stack([cx + pts[:, 0] * c - pts[:, 1] * s, cy + pts[:, 0] * s + pts[:, 1] * c])


def _window(poly_ij, rows, cols, pad=2):
    """Row/column bounds (i0, i1, j0, j1) of a polygon's bounding box in the grid, or None outside."""
    i0 = max(int(np.floor(poly_ij[:, 0].min())) - pad, 0)
    i1 = min(int(np.ceil(poly_ij[:, 0].max())) + pad + 1, rows)
    j0 = max(int(np.floor(poly_ij[:, 1].min())) - pad, 0)
    j1 = min(int(np.ceil(poly_ij[:, 1].max())) + pad + 1, cols)
    return None if i0 >= i1 or j0 >= j1 else (i0, i1, j0, j1)


def _fill(mask_shape, poly_ij):
    import cv2

    mask = np.zeros(mask_shape, np.uint8)
    cv2.fillPoly(mask, [np.round(poly_ij[:, ::-1] * 16).astype(np.int32)], 1, lineType=cv2.LINE_8, shift=4)
    return mask.astype(bool)


def generate_scene(
    width_m: float = 1000.0,
    height_m: float = 1500.0,
    res_m: float = 0.5,
    seed: int = 42,
    centre_lonlat: tuple[float, float] = (11.5700, 48.1400),
    base_height_m: float = 560.0,
    relief_m: float = 8.0,
    urban_fraction: float = 0.8,
    city_size_m: tuple[float, float] | None = None,
) -> Scene:
    """Generate a deterministic urban scene.

    Args:
        width_m, height_m: extent east-west and north-south, m.
        res_m: DSM cell size, m.
        seed: random seed (same seed, same scene).
        centre_lonlat: where the scene lies (its UTM zone follows).
        base_height_m: mean terrain height, m above the WGS84 ellipsoid.
        relief_m: standard deviation of the gentle terrain relief, m.
        urban_fraction: side fraction of the scene covered by the city blocks.
        city_size_m: (east-west, north-south) size of the city in metres, centred; overrides
            ``urban_fraction``.
    """
    import pyproj

    rng = np.random.default_rng(seed)
    lon0, lat0 = centre_lonlat
    zone = int((lon0 + 180.0) // 6.0) + 1
    epsg = (32600 if lat0 >= 0 else 32700) + zone
    to_utm = pyproj.Transformer.from_crs("EPSG:4326", f"EPSG:{epsg}", always_xy=True)
    ce, cn = to_utm.transform(lon0, lat0)
    cols, rows = int(round(width_m / res_m)), int(round(height_m / res_m))
    x0 = float(np.floor((ce - 0.5 * cols * res_m) / res_m) * res_m)
    y0 = float(np.ceil((cn + 0.5 * rows * res_m) / res_m) * res_m)

    # terrain: gentle relief over a few hundred metres, plus a slight regional slope
    terrain = base_height_m + relief_m * _smooth_noise(rng, (rows, cols), 800.0 / res_m, octaves=2)
    ii, jj = np.mgrid[0:rows, 0:cols]
    terrain += 0.004 * res_m * (jj - cols / 2) - 0.002 * res_m * (ii - rows / 2)
    dsm = terrain.copy()
    material = np.zeros((rows, cols), np.uint8)
    texture = 0.5 + 0.12 * _smooth_noise(rng, (rows, cols), 6.0 / res_m) + 0.05 * rng.standard_normal((rows, cols))

    # fields in the rural part: large patches of different albedo
    patches = _smooth_noise(rng, (rows, cols), 60.0 / res_m, octaves=1)
    texture += 0.15 * np.sign(patches) * (np.abs(patches) > 0.3)

    buildings: list[Building] = []
    # street grid of the city, slightly rotated
    angle = np.radians(rng.uniform(-20.0, 20.0))
    ca, sa = np.cos(angle), np.sin(angle)
    e_c, n_c = 0.5 * cols * res_m, 0.5 * rows * res_m  # scene-local metres from the top-left corner
    # local coordinates of every cell centre (metres east, north of the scene centre), rotated into the grid
    le = (jj + 0.5) * res_m - e_c
    ln = n_c - (ii + 0.5) * res_m
    u = le * ca + ln * sa
    v = -le * sa + ln * ca
    if city_size_m is not None:
        half_u, half_v = 0.5 * city_size_m[0], 0.5 * city_size_m[1]
    else:
        half_u, half_v = 0.5 * urban_fraction * width_m, 0.5 * urban_fraction * height_m
    block, street = 90.0, 16.0
    in_city = (np.abs(u) < half_u) & (np.abs(v) < half_v)
    on_street = in_city & ((np.mod(u + half_u, block) < street) | (np.mod(v + half_v, block) < street))
    material[on_street] = MATERIALS["road"]
    texture[on_street] = 0.22 + 0.03 * rng.standard_normal(int(on_street.sum()))

    def local_to_ij(pu, pv):
        pe = pu * ca - pv * sa
        pn = pu * sa + pv * ca
        return np.column_stack([(n_c - pn) / res_m - 0.5, (pe + e_c) / res_m - 0.5])

    def local_to_en(pu, pv):
        pe = pu * ca - pv * sa + e_c
        pn = pv * ca + pu * sa
        return np.column_stack([x0 + pe, y0 - n_c + pn])

    n_bu = int(np.floor(2 * half_u / block))
    n_bv = int(np.floor(2 * half_v / block))
    for bi in range(n_bu):
        for bj in range(n_bv):
            u0 = -half_u + bi * block + street
            v0 = -half_v + bj * block + street
            size = block - street
            kind = rng.random()
            if kind < 0.12:  # a park: grass and trees
                for _ in range(rng.integers(4, 12)):
                    tu, tv = u0 + rng.uniform(3, size - 3), v0 + rng.uniform(3, size - 3)
                    _add_tree(dsm, material, texture, terrain, local_to_ij(np.array([tu]), np.array([tv]))[0],
                              rng.uniform(3.0, 7.0) / res_m, rng.uniform(8.0, 20.0))
                continue
            # a block of 1..4 buildings, some with courtyards
            splits = rng.integers(1, 3)
            sub = size / splits
            for su in range(splits):
                for sv in range(splits):
                    margin = rng.uniform(2.0, 6.0)
                    bu0, bv0 = u0 + su * sub + margin, v0 + sv * sub + margin
                    bw, bh = sub - 2 * margin, sub - 2 * margin
                    if bw < 8 or bh < 8:
                        continue
                    bw *= rng.uniform(0.6, 1.0)
                    bh *= rng.uniform(0.6, 1.0)
                    height = float(np.clip(rng.lognormal(np.log(16.0), 0.55), 5.0, 60.0))
                    gable = height < 20.0 and rng.random() < 0.3
                    cu, cv = bu0 + bw / 2, bv0 + bh / 2
                    corners_uv = _rotated_rect(cu, cv, bw / 2, bh / 2, 0.0)
                    poly_ij = local_to_ij(corners_uv[:, 0], corners_uv[:, 1])
                    win = _window(poly_ij, rows, cols)
                    if win is None:
                        continue
                    (i0, i1, j0, j1) = win
                    mask = _fill((i1 - i0, j1 - j0), poly_ij - [i0, j0])
                    if not mask.any():
                        continue
                    sub_dsm, sub_mat, sub_tex = dsm[i0:i1, j0:j1], material[i0:i1, j0:j1], texture[i0:i1, j0:j1]
                    sub_ter = terrain[i0:i1, j0:j1]
                    base = float(np.min(sub_ter[mask]))
                    roof = base + height
                    if gable:
                        ridge = rng.uniform(3.0, 6.0)
                        along_u = bw >= bh  # ridge along the long side
                        su_, sv_ = u[i0:i1, j0:j1], v[i0:i1, j0:j1]
                        d = np.abs((sv_ - cv) if along_u else (su_ - cu)) / (0.5 * (bh if along_u else bw))
                        roof_field = roof + ridge * np.clip(1.0 - d, 0.0, 1.0)
                        sub_dsm[mask] = roof_field[mask]
                        sub_mat[mask] = MATERIALS["gable"]
                    else:
                        ridge = 0.0
                        sub_dsm[mask] = roof
                        sub_mat[mask] = MATERIALS["roof"]
                        if bw > 30 and bh > 30 and rng.random() < 0.35:  # courtyard
                            court = _rotated_rect(cu, cv, bw / 2 - 10, bh / 2 - 10, 0.0)
                            cmask = _fill((i1 - i0, j1 - j0), local_to_ij(court[:, 0], court[:, 1]) - [i0, j0])
                            sub_dsm[cmask] = sub_ter[cmask]
                            sub_mat[cmask] = MATERIALS["ground"]
                            mask &= ~cmask
                    sub_tex[mask] = np.clip(rng.uniform(0.35, 0.85) + 0.03 * rng.standard_normal(int(mask.sum())),
                                            0, 1)
                    buildings.append(Building(local_to_en(corners_uv[:, 0], corners_uv[:, 1]), base, roof,
                                              gable, ridge))
    # street trees and rural trees
    for _ in range(int(0.00012 * width_m * height_m)):
        tu, tv = rng.uniform(-0.5 * width_m, 0.5 * width_m), rng.uniform(-0.5 * height_m, 0.5 * height_m)
        ij = local_to_ij(np.array([tu]), np.array([tv]))[0]
        i, j = int(ij[0]), int(ij[1])
        if 0 <= i < rows and 0 <= j < cols and material[i, j] in (MATERIALS["ground"], MATERIALS["road"]) \
                and abs(dsm[i, j] - terrain[i, j]) < 0.5:
            _add_tree(dsm, material, texture, terrain, ij, rng.uniform(2.5, 5.0) / res_m, rng.uniform(6.0, 15.0))
    albedo = np.clip(texture, 0.02, 0.98).astype(np.float32)
    return Scene(dsm=dsm, terrain=terrain, material=material, albedo=albedo, x0=x0, y0=y0, res=res_m, epsg=epsg,
                 buildings=buildings, seed=seed,
                 description=f"{width_m:g} m x {height_m:g} m at {res_m:g} m, {len(buildings)} buildings, seed {seed}")


def _add_tree(dsm, material, texture, terrain, ij, radius_px, height):
    rows, cols = dsm.shape
    ci, cj = ij
    r = int(np.ceil(radius_px))
    i0, i1 = max(int(ci) - r, 0), min(int(ci) + r + 1, rows)
    j0, j1 = max(int(cj) - r, 0), min(int(cj) + r + 1, cols)
    if i0 >= i1 or j0 >= j1:
        return
    ii, jj = np.mgrid[i0:i1, j0:j1]
    d2 = ((ii - ci) ** 2 + (jj - cj) ** 2) / (radius_px * radius_px)
    crown = terrain[i0:i1, j0:j1] + height * np.sqrt(np.clip(1.0 - d2, 0.0, 1.0)) ** 0.7
    inside = (d2 < 1.0) & (crown > dsm[i0:i1, j0:j1])
    sub = dsm[i0:i1, j0:j1]
    sub[inside] = crown[inside]
    material[i0:i1, j0:j1][inside] = MATERIALS["tree"]
    texture[i0:i1, j0:j1][inside] = 0.30 + 0.08 * np.random.default_rng(int(ci * 7 + cj)).standard_normal(
        int(inside.sum()))


def scene_from_dsm(dsm: np.ndarray, geotransform, epsg: int, seed: int = 0) -> Scene:
    """A scene from a user's DSM (north-up, metres): materials and texture are derived from it."""
    from scipy.ndimage import grey_opening

    x0, res, _, y0, _, neg = geotransform
    if abs(abs(neg) - abs(res)) > 1e-9 * abs(res):
        raise ValueError("the DSM must have square cells")
    terrain = grey_opening(dsm, size=int(max(3, 40.0 / abs(res))))
    above = dsm - terrain
    material = np.zeros(dsm.shape, np.uint8)
    material[above > 2.5] = MATERIALS["roof"]
    rng = np.random.default_rng(seed)
    albedo = np.clip(0.5 + 0.12 * _smooth_noise(rng, dsm.shape, 6.0 / abs(res)) + 0.2 * (above > 2.5), 0.02, 0.98)
    return Scene(dsm=dsm.astype(np.float64), terrain=terrain, material=material, albedo=albedo.astype(np.float32),
                 x0=x0, y0=y0, res=abs(res), epsg=epsg, seed=seed, description="user DSM")
