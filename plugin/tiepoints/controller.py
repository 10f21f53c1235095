"""The controller of the tie-point tool: clicks in, suggestions, tie points and their adjustment out.

It works beside the :class:`~..epipolar.controller.EpipolarController` of the same
dock, which knows the two images (source = reference, usually the SAR image, on
the main map; target, usually the optical image, in the dock's view), converts
between canvas points and pixels, and draws the epipolar curves.

1. A click in the source image starts a *pending* point: its pixel, its epipolar
   curve in the target view (over the dock's heights, through the current
   correction) and the conjugate ``core.matching.conjugate.suggest_conjugate``
   suggests, searched along that curve in windows read with GDAL from the two
   rasters that hold the sensor models (``core.io.raster.RasterWindows``), on a worker thread
   (:mod:`.suggestion`): the click returns at once and the suggestion is drawn
   when it arrives.
2. Enter accepts the suggestion; a click in the target view places the point
   there instead.  Esc drops the pending point.  Either way the point gets *no*
   height (``h`` NaN) unless the user types one into the table: the height where
   it lies on its curve (the suggestion's ``h``, or :func:`height_on_curve` for a
   point placed by hand) is kept as ``h_curve``, information only.  The curve is
   drawn through the not yet corrected target model, and along it a bias and a
   height error look alike: a height taken from the curve would absorb the
   bias's component along the curve.
3. Every added, moved, switched off or deleted point is written to the
   GeoPackage table at once (:mod:`.store`) and the adjustment is computed again
   with ``core.adjustment.adjust`` (model shift, shift_drift or affine), heights
   from outside the image pair: a point's own ``h``, else the DEM the user chose
   (:meth:`TiePointController.set_dem`), else the constant height
   (:meth:`TiePointController.set_constant_height`).  Its corrected model becomes
   the target model of the curves (and of the next suggestion); the residuals are
   drawn as exaggerated arrows on both canvases (:mod:`.canvas_items`).  Errors
   of ``core`` are status messages.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from qgis.core import QgsCsException, QgsPointXY, QgsProject, QgsWkbTypes
from qgis.PyQt.QtCore import QCoreApplication, QObject, Qt, pyqtSignal
from qgis.PyQt.QtWidgets import QApplication

from ...core.adjustment import MODELS
from ...core.errors import InputError, SarStereoError
from ...core.io.dem import Dem
from ...core.matching.conjugate import METHODS
from ..epipolar.canvas_items import KEPT_COLOUR, HeightTicksItem, NumberLabelItem, make_marker, make_rubber_band
from ..epipolar.controller import NoCurve
from ..epipolar.map_tool import Role
from .adjustment import DEFAULT_MODEL, AdjustmentState
from .canvas_items import SuggestionItem, TiePointsItem
from .drawing import point_marks
from .store import TiePoint, TiePointStore, default_store_path, pair_key, read_tie_points, write_csv
from .suggestion import Finder, Request, Suggester

__all__ = ["Pending", "TiePointController", "height_on_curve", "heights_reason"]

#: the project entry (scope, key prefix) remembering each image pair's tie point file
PROJECT_SCOPE = "sar_optical_stereo"
PROJECT_KEY = "tiepoints/"
#: defaults of the suggestion (core.matching.conjugate.suggest_conjugate)
DEFAULT_WINDOW = 41
DEFAULT_MARGIN_PX = 6.0
DEFAULT_METHOD = "mi"
#: the fields of a point the table may edit
EDITABLE = ("ref_col", "ref_row", "tgt_col", "tgt_row", "h")


def heights_reason() -> str:
    """Why the points need heights from outside the image pair (one sentence, for tooltips and status)."""
    return QCoreApplication.translate(
        "TiePointController", "Along the epipolar curve a bias of the target image and a height error look alike, "
        "so the adjustment takes each point's height from elsewhere: its own h (typed into the table or loaded "
        "from a file), else the DEM (best for points on the ground), else the constant height.")


def height_on_curve(curve_col, curve_row, heights, col: float, row: float) -> tuple[float, float]:
    """The height of the point of a curve nearest to the pixel (col, row), and its distance (px).

    The curve is the polyline through (curve_col, curve_row) at ``heights`` (NaN vertices are left out); the
    height is interpolated linearly along the nearest segment.
    """
    c = np.asarray(curve_col, np.float64)
    r = np.asarray(curve_row, np.float64)
    h = np.asarray(heights, np.float64)
    ok = np.isfinite(c) & np.isfinite(r) & np.isfinite(h)
    c, r, h = c[ok], r[ok], h[ok]
    if c.size == 0:
        return math.nan, math.nan
    if c.size == 1:
        return float(h[0]), float(math.hypot(col - c[0], row - r[0]))
    dc, dr = np.diff(c), np.diff(r)
    length2 = dc * dc + dr * dr
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.where(length2 > 0, ((col - c[:-1]) * dc + (row - r[:-1]) * dr) / length2, 0.0)
    t = np.clip(t, 0.0, 1.0)
    dist = np.hypot(c[:-1] + t * dc - col, r[:-1] + t * dr - row)
    k = int(np.argmin(dist))
    return float(h[k] + t[k] * (h[k + 1] - h[k])), float(dist[k])


@dataclass
class Pending:
    """The point being measured: clicked in the source image, not accepted yet."""

    id: int
    ref_col: float
    ref_row: float
    point: QgsPointXY
    curve: object = None
    suggestion: object = None
    suggestion_ms: float = math.nan
    problem: str = ""
    #: the suggester's token of this point's request, and whether its answer is still awaited
    token: int = 0
    suggesting: bool = False


class TiePointController(QObject):
    """Suggests conjugates, keeps the tie points (written at once), adjusts and draws them.

    Signals:
        statusChanged(str, bool): a status text and whether it reports an error.
        pointsChanged(): the points or their adjustment changed (the table shows them again).
        pendingChanged(): a point started, was accepted or dropped.
        storeChanged(str): the GeoPackage the points are written to ("" for none).
    """

    statusChanged = pyqtSignal(str, bool)  # noqa: N815
    pointsChanged = pyqtSignal()  # noqa: N815
    pendingChanged = pyqtSignal()  # noqa: N815
    storeChanged = pyqtSignal(str)  # noqa: N815

    def __init__(self, epipolar, parent=None):
        super().__init__(parent)
        self.epipolar = epipolar
        self.canvases = epipolar.canvases
        self.adjustment = AdjustmentState(DEFAULT_MODEL)
        self.method = DEFAULT_METHOD
        self.window = DEFAULT_WINDOW
        self.margin_px = DEFAULT_MARGIN_PX
        self.store: TiePointStore | None = None
        self.pending: Pending | None = None
        self.selected: int | None = None
        self.suggestion_times_ms: list[float] = []
        source_canvas, target_canvas = self.canvases[Role.SOURCE], self.canvases[Role.TARGET]
        self._items = {Role.SOURCE: TiePointsItem(source_canvas), Role.TARGET: TiePointsItem(target_canvas)}
        for item in self._items.values():
            item.legend_title = self.tr("residuals")
        self._suggestion = SuggestionItem(target_canvas)
        self._curve_band = make_rubber_band(target_canvas, KEPT_COLOUR, width=2)
        self._curve_ticks = HeightTicksItem(target_canvas, KEPT_COLOUR, rank=0)
        self._curve_ticks.setVisible(False)
        self._pending_marker = None
        self._pending_number = None
        for canvas in self.canvases.values():
            canvas.destinationCrsChanged.connect(self._redraw)
        self.suggester = Suggester(self)
        self.suggester.finished.connect(self._suggestion_arrived)
        self.finder = Finder(self)
        self.finder.finished.connect(self._found)

    def tr(self, text: str) -> str:
        return QCoreApplication.translate("TiePointController", text)

    # the adjustment's settings and outcome live in .adjustment.AdjustmentState; these read and set them
    model = property(lambda self: self.adjustment.model, lambda self, v: setattr(self.adjustment, "model", v))
    dem = property(lambda self: self.adjustment.dem, lambda self, v: setattr(self.adjustment, "dem", v))
    dem_source = property(lambda self: self.adjustment.dem_source,
                          lambda self, v: setattr(self.adjustment, "dem_source", v))
    height = property(lambda self: self.adjustment.height, lambda self, v: setattr(self.adjustment, "height", v))
    result = property(lambda self: self.adjustment.result)
    adjustment_error = property(lambda self: self.adjustment.error)

    # -- state --------------------------------------------------------------------------------------
    @property
    def points(self) -> list[TiePoint]:
        return list(self.store.points) if self.store is not None else []

    def point(self, point_id: int) -> TiePoint | None:
        return next((p for p in self.points if p.id == point_id), None)

    @staticmethod
    def heights_reason() -> str:
        return heights_reason()

    def ready_text(self) -> str:
        return self.tr("Click a point of the source image on the map: its epipolar curve and a suggested "
                       "conjugate appear in the view below. Enter accepts the suggestion, a click in the view "
                       "places the point by hand, Esc drops it. Select a row to see its curve: a click in the "
                       "view then moves its target pixel, Del deletes it. Shift-click in the view: the curve "
                       "back in the source image.")

    # -- the image pair and the file ------------------------------------------------------------------
    def set_pair(self) -> bool:
        """The dock's layers changed: open the pair's tie point table (its points come back) and adjust."""
        if not self._items:  # cleaned up
            return False
        self._drop_pending()
        self.selected = None
        try:
            source, target = self.epipolar.pair()
        except SarStereoError:
            self.store = None
            self._after_change()
            self.storeChanged.emit("")
            return False
        return self.open_store(self._remembered_path(source.sensor, target.sensor)
                               or default_store_path(source.sensor, target.sensor))

    def open_store(self, path) -> bool:
        """Write the points to this GeoPackage from now on (its points, where it has any, are the tool's)."""
        try:
            self.store = TiePointStore.open(path)
        except SarStereoError as err:
            self.store = None
            self._status(str(err), error=True)
            self._after_change()
            self.storeChanged.emit("")
            return False
        self._remember_path()
        self._after_change()
        self.storeChanged.emit(str(self.store.path))
        return True

    def _pair_key(self) -> str | None:
        try:
            source, target = self.epipolar.pair()
        except SarStereoError:
            return None
        return PROJECT_KEY + pair_key(source.sensor, target.sensor)

    def _remembered_path(self, reference: str, target: str) -> str | None:
        path, ok = QgsProject.instance().readEntry(PROJECT_SCOPE, PROJECT_KEY + pair_key(reference, target), "")
        return path if ok and path else None

    def _remember_path(self) -> None:
        """Keep the pair's file in the project (a saved project opens the tool on it again); the project's
        modified flag stays as it was where only this entry changed."""
        key = self._pair_key()
        project = QgsProject.instance()
        if key is None or self.store is None:
            return
        old, _ = project.readEntry(PROJECT_SCOPE, key, "")
        if old == str(self.store.path):
            return
        dirty = project.isDirty()
        project.writeEntry(PROJECT_SCOPE, key, str(self.store.path))
        if not dirty:
            project.setDirty(False)

    # -- the user's actions -----------------------------------------------------------------------------
    def start(self, point: QgsPointXY) -> Pending | None:
        """A click in the source image (map coordinates of the main map): the pending point, its curve and
        the suggested conjugate."""
        if self.store is None:
            self._status(self.tr("Choose two images with sensor models first."), error=True)
            return None
        try:
            col, row = self.epipolar.pixel_of(point, Role.SOURCE)
            source, _ = self.epipolar.pair()
        except QgsCsException:
            self._status(self.tr("The point cannot be transformed into the layer's coordinate reference system."),
                         error=True)
            return None
        except SarStereoError as err:
            self._status(str(err), error=True)
            return None
        width, height = source.display.width, source.display.height
        if not (0.0 <= col <= width and 0.0 <= row <= height):
            self._status(self.tr("The point ({col:.1f}, {row:.1f}) lies outside the source image ({w} x {h} px)."
                                 ).format(col=col, row=row, w=width, h=height), error=True)
            return None
        self._drop_pending()
        self.selected = None
        pending = Pending(self.store.next_id(), col, row, QgsPointXY(point))
        self.pending = pending
        canvas = self.canvases[Role.SOURCE]
        self._pending_marker = make_marker(canvas, pending.point, KEPT_COLOUR)
        self._pending_number = NumberLabelItem(canvas, KEPT_COLOUR, str(pending.id), pending.point)
        try:
            pending.curve = self.epipolar.curve_of_pixel(col, row, Role.SOURCE)
        except (NoCurve, SarStereoError, QgsCsException) as problem:
            pending.problem = self.tr("no epipolar curve: {detail}").format(detail=str(problem))
        self._suggest(pending)
        self._redraw()
        self.pendingChanged.emit()
        self._status(self._pending_text(pending), error=not pending.suggesting and pending.suggestion is None)
        return pending

    def _suggest(self, pending: Pending) -> None:
        """Ask the worker for the conjugate (:mod:`.suggestion`); it arrives in :meth:`_suggestion_arrived`."""
        if pending.curve is None:
            return
        source, target = self.epipolar.pair()
        pending.token = self.suggester.request(Request(
            source.sensor, target.sensor, source.rpc, self.epipolar.target_model, pending.ref_col, pending.ref_row,
            self.epipolar.h_min, self.epipolar.h_max, self.window, self.margin_px, self.method))
        pending.suggesting = True

    def _suggestion_arrived(self, answer) -> None:
        pending = self.pending
        if pending is None or not pending.suggesting or pending.token != answer.token:
            return  # a point dropped or superseded meanwhile
        pending.suggesting = False
        pending.suggestion, pending.problem, pending.suggestion_ms = answer.suggestion, answer.problem, answer.ms
        if pending.suggestion is not None:
            self.suggestion_times_ms.append(pending.suggestion_ms)
        self._redraw()
        self.pendingChanged.emit()
        self._status(self._pending_text(pending), error=pending.suggestion is None)

    def find_automatic(self) -> bool:
        """Find tie points over the whole pair with ``sarstereo:tiepoints``'s finder (structure windows for a SAR
        image, else SIFT features; the dock's heights, and its DEM where chosen), on a worker thread; they are
        added to the table when found (:meth:`_found`).  False: nothing started (no pair, or already running)."""
        if self.store is None:
            self._status(self.tr("Choose two images with sensor models first."), error=True)
            return False
        if self.finder.busy:
            self._status(self.tr("The automatic tie points are still being found."), error=False)
            return False
        try:
            source, target = self.epipolar.pair()
        except SarStereoError as err:
            self._status(str(err), error=True)
            return False
        from ...core.matching.tiepoint_job import find_tie_points

        paths, h_min, h_max, dem = (source.sensor, target.sensor), self.epipolar.h_min, self.epipolar.h_max, self.dem
        self.finder.start(lambda progress: find_tie_points(*paths, h_min=h_min, h_max=h_max, dem=dem,
                                                           keep_quicklooks=False, progress=progress))
        self._status(self.tr("Finding tie points automatically over the whole pair (a few seconds)..."), error=False)
        return True

    def _found(self, answer) -> None:
        job = answer.suggestion
        if job is None:
            self._status(self.tr("No automatic tie points: {problem}").format(problem=answer.problem), error=True)
            return
        if self.store is None:
            return
        found, first = job.points, self.store.next_id()
        h_matched = found.summary.get("h_matched", found.h)
        new = [TiePoint(first + k, True, float(found.ref_col[k]), float(found.ref_row[k]), float(found.tgt_col[k]),
                        float(found.tgt_row[k]), h=math.nan, score=float(found.score[k]), placed="auto",
                        h_curve=float(h_matched[k])) for k in range(len(found))]
        if not self._write(lambda: self.store.replace_all(self.points + new)):
            return
        self._after_change()
        s = found.summary
        self._status(self.tr("{n} tie points found automatically ({method}, {s:.1f} s; across the curves "
                             "{across:+.2f} px); their heights for the adjustment: the DEM's, else the constant "
                             "height. {summary}").format(n=len(new), method=job.method, s=answer.ms / 1000.0,
                                                         across=s.get("across_median_px", math.nan),
                                                         summary=self._summary_text()),
                     error=bool(self.adjustment_error))

    def accept(self) -> TiePoint | None:
        """Enter: the pending point with the suggested conjugate becomes a tie point."""
        pending = self.pending
        if pending is None:
            self._status(self.tr("No point to accept: click a point of the source image first."), error=True)
            return None
        if pending.suggesting:  # Enter before the answer: wait for it (the worker is on it already)
            self.suggester.wait()
        if pending.suggestion is None:
            self._status(self.tr("Point {id} has no suggestion ({problem}); click its conjugate in the view "
                                 "below to place it by hand, or Esc to drop it.").format(
                id=pending.id, problem=pending.problem or self.tr("none found")), error=True)
            return None
        s = pending.suggestion
        point = TiePoint(pending.id, True, pending.ref_col, pending.ref_row, float(s.col), float(s.row),
                         h=math.nan, score=float(s.score), placed="suggestion", h_curve=float(s.h))
        return self._add(point, self.tr("Point {id}: the suggestion ({col:.2f}, {row:.2f}) accepted"))

    def place(self, point: QgsPointXY) -> TiePoint | None:
        """A click in the target view: the pending point's conjugate by hand, else the selected point's
        target pixel moved there, else a hint."""
        if self.pending is None and self.selected is None:
            self._status(self.tr("Click a point of the source image on the map first (or select a tie point "
                                 "in the table to move it)."), error=False)
            return None
        try:
            col, row = self.epipolar.pixel_of(point, Role.TARGET)
        except QgsCsException:
            self._status(self.tr("The point cannot be transformed into the layer's coordinate reference system."),
                         error=True)
            return None
        except SarStereoError as err:
            self._status(str(err), error=True)
            return None
        if self.pending is not None:
            pending = self.pending
            h_curve, dist = self._height_at(pending.curve, col, row)
            tie = TiePoint(pending.id, True, pending.ref_col, pending.ref_row, col, row, h=math.nan,
                           score=math.nan, placed="hand", h_curve=h_curve)
            return self._add(tie, self.tr("Point {id} placed by hand at ({col:.2f}, {row:.2f})"), dist)
        old = self.point(self.selected)
        if old is None:
            self.selected = None
            return None
        h_curve, dist = self._height_at(self._curve_of(old), col, row)
        # the same feature of the source image: its own height (if any) stays
        moved = replace(old, tgt_col=col, tgt_row=row, score=math.nan, placed="edited", h_curve=h_curve)
        if not self._write(lambda: self.store.update(moved)):
            return None
        self._after_change()
        self._status(self._placed_text(moved, dist, self.tr("Point {id} moved to ({col:.2f}, {row:.2f})")),
                     error=bool(self.adjustment_error))
        return moved

    def cancel(self) -> bool:
        """Esc: drop the pending point, else end the selection; returns whether there was either."""
        if self.pending is not None:
            dropped = self.pending.id
            self._drop_pending()
            self._redraw()
            self.pendingChanged.emit()
            self._status(self.tr("Point {id} dropped. {ready}").format(id=dropped, ready=self.ready_text()),
                         error=False)
            return True
        if self.selected is not None:
            self.select(None)
            return True
        return False

    def select(self, point_id: int | None) -> None:
        """Show this point's curve and ring (None: none); a click in the target view then moves it."""
        if point_id is not None and self.point(point_id) is None:
            point_id = None
        if point_id is not None and self.pending is not None:
            self._drop_pending()
            self.pendingChanged.emit()
        self.selected = point_id
        self._redraw()
        if point_id is not None:
            p = self.point(point_id)
            self._status(self.tr("Point {id} selected (its curve is drawn): a click in the view below moves its "
                                 "target pixel, Del deletes it, Esc ends the selection.").format(id=p.id),
                         error=False)

    def set_enabled(self, point_id: int, enabled: bool) -> None:
        old = self.point(point_id)
        if old is None or old.enabled == bool(enabled):
            return
        new = replace(old, enabled=bool(enabled))
        if self._write(lambda: self.store.update(new)):
            self._after_change()

    def edit(self, point_id: int, field: str, value: float) -> bool:
        """Set one of a point's pixels or its height (the table's cells)."""
        old = self.point(point_id)
        if old is None or field not in EDITABLE:
            return False
        value = float(value)
        if field != "h" and not math.isfinite(value):
            self._status(self.tr("A pixel coordinate must be a number."), error=True)
            return False
        new = replace(old, **{field: value}, placed="edited" if field.startswith("tgt") else old.placed)
        if new == old:
            return True
        if field != "h":  # where the typed pixel lies on the (current) curve, for information
            h_curve, _ = self._height_at(self._curve_of(new), new.tgt_col, new.tgt_row)
            new = replace(new, h_curve=h_curve)
        if not self._write(lambda: self.store.update(new)):
            return False
        self._after_change()
        return True

    def delete(self, ids) -> int:
        ids = [i for i in ids if self.point(i) is not None]
        if not ids:
            return 0
        if not self._write(lambda: self.store.delete(ids)):
            return 0
        if self.selected in ids:
            self.selected = None
        self._after_change()
        self._status(self.tr("Deleted point(s) {ids}.").format(ids=", ".join(map(str, ids))), error=False)
        return len(ids)

    def set_model(self, model: str) -> None:
        if model not in MODELS:
            raise InputError(f"Unknown bias model {model!r}.")
        if model != self.model:
            self.model = model
            self._after_change()

    def set_dem(self, source: str | None) -> bool:
        """The DEM of the points without h: a GDAL name (``core.io.dem.Dem.open``, its vertical datum as the file
        declares it, else EGM96), or None / "" for none.  Adjusts again; returns whether the DEM is in use."""
        source = str(source or "")
        if source == self.dem_source and (self.dem is not None or not source):
            return self.dem is not None
        self.dem, self.dem_source = None, ""
        problem = ""
        if source:
            QApplication.setOverrideCursor(Qt.CursorShape.WaitCursor)
            try:
                self.dem = Dem.open(source, vertical_datum="auto")
                self.dem_source = source
            except SarStereoError as err:
                problem = str(err)
            except MemoryError:
                problem = self.tr("{source} does not fit in memory.").format(source=source)
            finally:
                QApplication.restoreOverrideCursor()
        self._after_change()
        if problem:
            self._status(self.tr("The DEM is not used: {problem}").format(problem=problem), error=True)
            return False
        self._status(self._heights_text(), error=bool(self.adjustment_error))
        return self.dem is not None

    def set_constant_height(self, height: float | None, adjust_now: bool = True, report: bool = True) -> None:
        """The height (m, ellipsoidal) of the points with neither an h nor DEM coverage (None: none); adjusts
        again (``adjust_now``) and says so in the status line (``report``)."""
        height = None if height is None or not math.isfinite(float(height)) else float(height)
        if height == self.height:
            return
        self.height = height
        if adjust_now:
            self._after_change()
            if report:
                self._status(self._heights_text(), error=bool(self.adjustment_error))

    def _heights_text(self) -> str:
        """The status after the DEM or the constant height changed: where the heights come from, and why."""
        constant = self.tr("the constant height {h:.1f} m").format(h=self.height) if self.height is not None \
            else self.tr("no constant height")
        if self.dem is not None:
            text = self.tr("Points without h take their heights from {dem}, else {constant}.").format(
                dem=self.dem.description, constant=constant)
            if self.dem.datum_note:
                text = f"{self.dem.datum_note} {text}"
        else:
            text = self.tr("Points without h take {constant} (no DEM).").format(constant=constant)
        text = f"{text} {self.heights_reason()}"
        summary = self._summary_text()
        return f"{text} {summary}" if summary else text

    def set_matching(self, method: str | None = None, window: int | None = None) -> None:
        if method is not None:
            if method not in METHODS:
                raise InputError(f"Unknown similarity method {method!r}.")
            self.method = method
        if window is not None:
            self.window = int(window)

    def heights_changed(self) -> None:
        """The dock's heights changed: the drawn curve follows."""
        if self.pending is not None:
            try:
                self.pending.curve = self.epipolar.curve_of_pixel(self.pending.ref_col, self.pending.ref_row)
            except (NoCurve, SarStereoError, QgsCsException):
                self.pending.curve = None
        self._redraw()

    # -- files ---------------------------------------------------------------------------------------
    def load(self, path) -> int:
        """Put the points of a GeoPackage or CSV file in the place of the tool's (written to its table)."""
        if self.store is None:
            self._status(self.tr("Choose two images with sensor models first."), error=True)
            return 0
        try:
            points = read_tie_points(path)
        except SarStereoError as err:
            self._status(str(err), error=True)
            return 0
        self._drop_pending()
        self.selected = None
        if not self._write(lambda: self.store.replace_all(points)):
            return 0
        self._after_change()
        self.pendingChanged.emit()
        self._status(self.tr("Loaded {n} tie points from {path}; they are written to {store}.").format(
            n=len(points), path=path, store=self.store.path), error=False)
        return len(points)

    def export_csv(self, path):
        """Write the points to a CSV file with their ground points (the reference model at their heights: their
        own h, else the height the adjustment took for them; empty where neither is known)."""
        points = self.points
        lonlat = None
        try:
            source, _ = self.epipolar.pair()
            h = np.array([p.h if math.isfinite(p.h) else self.height_used(p.id)[0] for p in points], np.float64)
            ok = np.isfinite(h)
            lon, lat = np.full(h.shape, np.nan), np.full(h.shape, np.nan)
            if ok.any():
                cols = np.array([p.ref_col for p in points])[ok]
                rows = np.array([p.ref_row for p in points])[ok]
                lon[ok], lat[ok] = source.rpc.localise(cols, rows, h[ok], on_failure="nan")
            lonlat = (lon, lat)
        except SarStereoError:
            pass
        try:
            written = write_csv(points, path, lonlat)
        except SarStereoError as err:
            self._status(str(err), error=True)
            return None
        self._status(self.tr("Exported {n} tie points to {path}.").format(n=len(points), path=written), error=False)
        return written

    def save_as(self, path) -> bool:
        """Write the points to another GeoPackage and go on writing there."""
        if self.store is None:
            self._status(self.tr("Choose two images with sensor models first."), error=True)
            return False
        try:
            self.store = self.store.copy_to(path)
        except SarStereoError as err:
            self._status(str(err), error=True)
            return False
        self._remember_path()
        self.storeChanged.emit(str(self.store.path))
        self._status(self.tr("The tie points are written to {path} from now on.").format(path=self.store.path),
                     error=False)
        return True

    def adjustment_parameters(self, **outputs) -> dict:
        """The parameters of ``sarstereo:blockadjustment`` for these points and heights (``outputs`` added).

        Raises:
            SarStereoError: no usable image pair, or no table.
        """
        source, target = self.epipolar.pair()
        if self.store is None:
            raise InputError(self.tr("There is no tie point table."))
        params = {"REFERENCE_RASTER": source.sensor, "TARGET_RASTER": target.sensor,
                  "TIE_POINTS": self.store.uri, "MODEL": self.model, "DEM": self.dem_source or None,
                  "HEIGHT": self.height}
        params.update(outputs)
        return params

    # -- the adjustment ------------------------------------------------------------------------------------
    def _add(self, point: TiePoint, what: str, dist: float = math.nan) -> TiePoint | None:
        if not self._write(lambda: self.store.add(point)):
            return None
        self._drop_pending()
        self.pendingChanged.emit()
        self._after_change()
        self._status(self._placed_text(point, dist, what), error=bool(self.adjustment_error))
        return point

    def _write(self, change) -> bool:
        try:
            change()
        except SarStereoError as err:
            self._status(str(err), error=True)
            return False
        return True

    def _after_change(self) -> None:
        self._adjust()
        self._redraw()
        self.pointsChanged.emit()

    def _adjust(self) -> None:
        target_model = None
        if self.points:
            try:
                source, target = self.epipolar.pair()
            except SarStereoError as err:
                self.adjustment.result, self.adjustment.error = None, str(err)
            else:
                target_model = self.adjustment.run(self.points, source.rpc, target.rpc)
        else:
            self.adjustment.run([], None, None)
        self.epipolar.set_target_model(target_model)
        if self.pending is not None:  # its curve through the new correction
            try:
                self.pending.curve = self.epipolar.curve_of_pixel(self.pending.ref_col, self.pending.ref_row)
            except (NoCurve, SarStereoError, QgsCsException):
                pass

    def summary(self) -> dict:
        """What the table's summary shows (:meth:`.adjustment.AdjustmentState.summary`)."""
        return self.adjustment.summary(len(self.points))

    def _summary_text(self) -> str:
        s = self.summary()
        if s.get("error"):
            return self.tr("Adjustment: {error}").format(error=s["error"])
        if "rms_px" not in s:
            return ""
        return self.tr("{model}: RMS {rms:.2f} px over {used} points.").format(
            model=s["model"], rms=s["rms_px"], used=s["n_used"])

    def height_used(self, point_id: int) -> tuple[float, str]:
        """(height, source) the adjustment took for a point (:meth:`.adjustment.AdjustmentState.height_used`)."""
        return self.adjustment.height_used(point_id)

    def residuals(self, point_id: int) -> tuple[float, float, float, str]:
        """(res col, res row, length (px, target image), state) of a point; NaN without an adjustment."""
        point = self.point(point_id)
        return self.adjustment.residuals(point_id, None if point is None else point.enabled)

    # -- drawing ----------------------------------------------------------------------------------------
    def _curve_of(self, point: TiePoint):
        try:
            return self.epipolar.curve_of_pixel(point.ref_col, point.ref_row, Role.SOURCE)
        except (NoCurve, SarStereoError, QgsCsException):
            return None

    @staticmethod
    def _height_at(curve, col: float, row: float) -> tuple[float, float]:
        if curve is None:
            return math.nan, math.nan
        return height_on_curve(curve.curve_col, curve.curve_row, curve.heights, col, row)

    def _redraw(self, *args) -> None:
        """Draw the points, their residuals, the pending or selected point's curve and the suggestion again."""
        if not self._items:
            return
        try:
            self.epipolar.pair()
            usable = True
        except SarStereoError:
            usable = False
        marks = point_marks(self.points if usable else [], self.result, self.epipolar.pixels_to_canvas,
                            self.selected)
        for role, item in self._items.items():
            item.set_marks(marks[role])
        self._draw_curve()
        self._draw_suggestion()

    def _draw_curve(self) -> None:
        curve = None
        if self.pending is not None:
            curve = self.pending.curve
        elif self.selected is not None and self.point(self.selected) is not None:
            curve = self._curve_of(self.point(self.selected))
        if curve is None:
            self._curve_band.reset(QgsWkbTypes.GeometryType.LineGeometry)
            self._curve_band.hide()
            self._curve_ticks.clear()
            return
        self._curve_band.setToGeometry(curve.canvas_geometry())
        self._curve_band.show()
        self._curve_ticks.set_ticks(curve.ticks)

    def _draw_suggestion(self) -> None:
        s = self.pending.suggestion if self.pending is not None else None
        point = self.epipolar.pixel_to_canvas(Role.TARGET, s.col, s.row) if s is not None else None
        if point is None:
            self._suggestion.clear()
            return
        self._suggestion.set_suggestion(point, self.tr("{id}: {method} {score:.2f} · distinct {distinct:.2f} · "
                                                       "Enter").format(id=self.pending.id, method=s.method.upper(),
                                                                       score=s.score, distinct=s.distinctness))

    def _drop_pending(self) -> None:
        if self.pending is not None and self.pending.suggesting:
            self.suggester.cancel()
        self.pending = None
        for item in (self._pending_marker, self._pending_number):
            _remove(item)
        self._pending_marker = self._pending_number = None
        self._suggestion.clear()

    # -- accessors for the dock and the tests -----------------------------------------------------------
    def suggestion_item(self) -> SuggestionItem:
        return self._suggestion

    def points_item(self, role: Role) -> TiePointsItem:
        return self._items[role]

    def curve_band(self):
        """The rubber band of the pending (or selected) point's curve, on the target canvas."""
        return self._curve_band

    def pending_marker(self):
        return self._pending_marker

    def canvas_items(self) -> list:
        items = list(self._items.values()) + [self._suggestion, self._curve_band, self._curve_ticks]
        return items + [i for i in (self._pending_marker, self._pending_number) if i is not None]

    def set_graphics_visible(self, visible: bool) -> None:
        for item in self._items.values():
            item.setVisible(visible and bool(item.marks))
        self._suggestion.setVisible(visible and self._suggestion.point() is not None)
        self._curve_band.setVisible(visible and self._curve_band.numberOfVertices() > 0)
        self._curve_ticks.setVisible(visible and bool(self._curve_ticks.ticks))
        for item in (self._pending_marker, self._pending_number):
            if item is not None:
                item.setVisible(visible)

    def cleanup(self) -> None:
        self._drop_pending()
        self.suggester.shutdown()
        self.finder.shutdown()
        for item in self.canvas_items():
            _remove(item)
        self._items = {}
        for canvas in self.canvases.values():
            try:
                canvas.destinationCrsChanged.disconnect(self._redraw)
            except (TypeError, RuntimeError):
                pass
        self.store = None

    # -- texts -------------------------------------------------------------------------------------------
    def _pending_text(self, pending: Pending) -> str:
        where = self.tr("Point {id} at source pixel ({col:.1f}, {row:.1f})").format(
            id=pending.id, col=pending.ref_col, row=pending.ref_row)
        s = pending.suggestion
        if pending.suggesting:
            return self.tr("{where}: suggesting its conjugate along the curve... A click in the view below places "
                           "the point by hand, Esc drops it.").format(where=where)
        if s is None:
            return self.tr("{where}: no suggestion ({problem}). Click its conjugate in the view below to place "
                           "it by hand, Esc drops it.").format(where=where, problem=pending.problem)
        return self.tr("{where}: suggested conjugate ({col:.2f}, {row:.2f}) at {h:.1f} m, {method} {score:.3f}, "
                       "distinctness {distinct:.2f} ({ms:.0f} ms). Enter accepts it, a click in the view below "
                       "places the point by hand, Esc drops it.").format(
            where=where, col=s.col, row=s.row, h=s.h, method=s.method.upper(), score=s.score,
            distinct=s.distinctness, ms=pending.suggestion_ms)

    def _placed_text(self, point: TiePoint, dist: float, what: str) -> str:
        """``what`` (a text with {id}, {col}, {row}: "Point 3 placed by hand at (col, row)"), then ", on the
        curve at 583.2 m (0.4 px from it); its height for the adjustment: the DEM's, 567.4 m." and the
        adjustment's summary."""
        text = what.format(id=point.id, col=point.tgt_col, row=point.tgt_row)
        if math.isfinite(point.h_curve):
            text += self.tr(", on the curve at {h:.1f} m").format(h=point.h_curve)
            if math.isfinite(dist):
                text += self.tr(" ({dist:.1f} px from it)").format(dist=dist)
        h, source = self.height_used(point.id)
        if math.isfinite(point.h):
            text += self.tr("; its height for the adjustment: its own h, {h:.1f} m.").format(h=point.h)
        elif source == "DEM":
            text += self.tr("; its height for the adjustment: the DEM's, {h:.1f} m.").format(h=h)
        elif source == "constant":
            text += self.tr("; its height for the adjustment: the constant height, {h:.1f} m.").format(h=h)
        else:
            text += self.tr("; it has no height (type its h into the table, or choose a DEM or a constant "
                            "height).")
        summary = self._summary_text()
        return f"{text} {summary}" if summary else text

    def _status(self, text: str, error: bool) -> None:
        self.statusChanged.emit(text, error)


def _remove(item) -> None:
    if item is None:
        return
    try:
        scene = item.scene()
        if scene is not None:
            scene.removeItem(item)
    except RuntimeError:
        pass
