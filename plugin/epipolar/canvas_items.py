"""Canvas items of the epipolar tool: height ticks with labels, curve numbers, and the rubber-band styles.

:class:`HeightTicksItem` paints short marks across a curve at round heights and a
text label at some of them.  It is given candidate ticks in map coordinates
(computed by the controller through ``core``, at a fine height step) and decides
at every paint, from where they fall on the screen, which to draw: ticks at
least :data:`TICK_SPACING_PX` apart and labels at least :data:`LABEL_SPACING_PX`
apart (and never overlapping), both at round heights.  Zooming in shows more
labels, zooming out fewer, without recomputing any curve.

:class:`NumberLabelItem` paints a kept curve's number ("1", "2"...) in a disc, once
next to the clicked point's marker and once at the curve's low end, so the two
can be matched at a glance.

Labels of different curves on one canvas do not cover each other: each ticks item
has a rank (kept curves 1, 2... in their order, the live curve last) and leaves
out its labels that would overlap a number disc or a label of a curve ranked
before it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from qgis.core import QgsPointXY, QgsRectangle, QgsWkbTypes
from qgis.gui import QgsMapCanvasItem, QgsRubberBand, QgsVertexMarker
from qgis.PyQt.QtCore import QPointF, QRectF, Qt
from qgis.PyQt.QtGui import QColor, QFont, QFontMetricsF, QPainterPath, QPen

#: colours of the live (following the mouse) and the kept curves
LIVE_COLOUR = QColor(255, 196, 0)
KEPT_COLOUR = QColor(235, 40, 110)
#: on-screen sizes, px
TICK_HALF_LENGTH_PX = 6.0
LABEL_GAP_PX = 4.0
#: the least on-screen distance between two drawn ticks, and between two drawn height labels, px
TICK_SPACING_PX = 10.0
LABEL_SPACING_PX = 60.0
#: labels' boxes keep at least this much space between them, px
LABEL_PADDING_PX = 4.0
#: how many times the candidate tick step the drawn ticks and labels may be apart (1, 2, 5 x 10^k)
_MULTIPLES = tuple(m * 10 ** e for e in range(6) for m in (1, 2, 5))
#: the margin the item's bounding box keeps around its ticks, px (labels are drawn inside it)
_MARGIN_PX = 140.0
#: number discs: radius, and how far from their anchor they are drawn, px
NUMBER_RADIUS_PX = 9.0
NUMBER_OFFSET_PX = 16.0
#: a number beyond a curve's end moves this far to the side away from the height labels, px
NUMBER_SIDE_PX = 10.0


@dataclass
class Tick:
    """One candidate height mark: its point on the curve, the curve's direction there, and its label text.

    Attributes:
        point: the tick's centre, map coordinates of the canvas.
        direction: (dx, dy) of the curve at the tick, map units (any length).
        label: the text painted next to the tick where it gets a label ("" for never).
        height_m: the height the tick marks.
    """

    point: QgsPointXY
    direction: tuple[float, float]
    label: str
    height_m: float


@dataclass
class _Placed:
    """A tick on the screen (item coordinates, px): centre, unit normal (pointing right), label box."""

    tick: Tick
    centre: QPointF
    normal: tuple[float, float]


def make_rubber_band(canvas, colour: QColor, width: int = 2, dashed: bool = False) -> QgsRubberBand:
    """A line rubber band (explicit geometry type) in the given style."""
    band = QgsRubberBand(canvas, QgsWkbTypes.GeometryType.LineGeometry)
    band.setStrokeColor(colour)
    band.setWidth(int(width))
    if dashed:
        band.setLineStyle(Qt.PenStyle.DashLine)
    band.setZValue(20)
    return band


def make_marker(canvas, point: QgsPointXY, colour: QColor) -> QgsVertexMarker:
    """A cross-in-a-box marker at ``point`` (map coordinates of ``canvas``)."""
    marker = QgsVertexMarker(canvas)
    marker.setIconType(QgsVertexMarker.IconType.ICON_X)
    marker.setIconSize(14)
    marker.setPenWidth(3)
    marker.setColor(colour)
    marker.setCenter(point)
    marker.setZValue(30)
    return marker


def _steps_apart(heights: list[float]) -> float:
    """The candidate tick step: the smallest difference between successive heights."""
    diffs = [b - a for a, b in zip(heights, heights[1:]) if b - a > 1e-9]
    return min(diffs) if diffs else 1.0


def _is_round(step: float) -> bool:
    """Whether a step is 1, 2 or 5 x 10^k (4 m or 25 m are not)."""
    if not step > 0:
        return False
    mantissa = step / 10 ** math.floor(math.log10(step) + 1e-9)
    return any(abs(mantissa - m) < 1e-6 for m in (1.0, 2.0, 5.0))


def _on_multiple(h: float, step: float) -> bool:
    ratio = h / step
    return abs(ratio - round(ratio)) < 1e-6


#: the label-bearing items of each canvas (by id of the canvas), in the order they were made
_ON_CANVAS: dict[int, list] = {}


def _canvas_items(canvas) -> list:
    """The live label-bearing items of a canvas (those taken off its scene are forgotten)."""
    alive = []
    for item in _ON_CANVAS.get(id(canvas), []):
        try:
            if item.scene() is not None:
                alive.append(item)
        except RuntimeError:  # deleted with its canvas
            continue
    _ON_CANVAS[id(canvas)] = alive
    return alive


def _register(canvas, item) -> None:
    _canvas_items(canvas).append(item)


class HeightTicksItem(QgsMapCanvasItem):
    """Ticks across a curve at round heights, with height labels at some of them (chosen by screen distance)."""

    def __init__(self, canvas, colour: QColor, rank: float = math.inf):
        super().__init__(canvas)
        self._canvas = canvas
        self._colour = QColor(colour)
        self.rank = float(rank)  # labels give way to those of items of a lower rank (the live curve: inf)
        self._ticks: list[Tick] = []
        self._font = QFont()
        self._font.setPointSizeF(9.0)
        self._font.setBold(True)
        self._metrics = QFontMetricsF(self._font)
        self.setZValue(25)
        _register(canvas, self)

    # -- data -------------------------------------------------------------------------
    @property
    def ticks(self) -> list[Tick]:
        """Every candidate tick (the drawn ones are :meth:`shown_ticks`)."""
        return list(self._ticks)

    def set_ticks(self, ticks: list[Tick]) -> None:
        self._ticks = sorted(ticks, key=lambda t: t.height_m)
        self.updatePosition()
        self.setVisible(bool(self._ticks))
        self.update()

    def clear(self) -> None:
        self.set_ticks([])

    # -- what is drawn at the canvas's current scale ---------------------------------------
    def shown_ticks(self) -> list[Tick]:
        """The ticks drawn now: at round heights, at least TICK_SPACING_PX apart on the screen."""
        return [p.tick for p in self._shown(self._place())]

    def shown_labels(self) -> list[tuple[str, QPointF]]:
        """The labels drawn now, with their tick's screen position (canvas pixels)."""
        origin = self.pos()
        return [(p.tick.label, p.centre + origin) for p in self._labelled(self._shown(self._place()))]

    def labels(self) -> list[str]:
        """The texts of the labels drawn now."""
        return [text for text, _ in self.shown_labels()]

    def _place(self) -> list[_Placed]:
        """Every candidate tick in item coordinates (px), with the curve's screen normal there."""
        origin = self.pos()
        placed = []
        for tick in self._ticks:
            centre = self.toCanvasCoordinates(tick.point) - origin
            ahead = self.toCanvasCoordinates(QgsPointXY(tick.point.x() + tick.direction[0],
                                                        tick.point.y() + tick.direction[1])) - origin
            dx, dy = ahead.x() - centre.x(), ahead.y() - centre.y()
            norm = math.hypot(dx, dy)
            if not (norm > 0 and math.isfinite(norm)):
                dx, dy, norm = 1.0, 0.0, 1.0
            nx, ny = -dy / norm, dx / norm  # screen normal to the curve
            if nx < 0:  # labels always to the right of the curve
                nx, ny = -nx, -ny
            placed.append(_Placed(tick, centre, (nx, ny)))
        return placed

    def _label_box(self, p: _Placed) -> QRectF:
        reach = TICK_HALF_LENGTH_PX + LABEL_GAP_PX
        x = p.centre.x() + p.normal[0] * reach
        y = p.centre.y() + p.normal[1] * reach + self._metrics.ascent() / 2.0 - 1.0
        width = self._metrics.horizontalAdvance(p.tick.label) if hasattr(self._metrics, "horizontalAdvance") \
            else self._metrics.width(p.tick.label)
        return QRectF(x, y - self._metrics.ascent(), width, self._metrics.height())

    def _thin(self, placed: list[_Placed], spacing_px: float, with_boxes: bool) -> list[_Placed]:
        """The ticks at the heights k x step (k = 1, 2, 5, 10..., k x step itself 1, 2 or 5 x 10^n) whose
        neighbours lie at least ``spacing_px`` apart (and, with boxes, whose labels do not overlap); the
        smallest such k wins.  Where even the coarsest k leaves two too close, the single roundest tick."""
        if len(placed) < 2:
            return list(placed)
        step = _steps_apart([p.tick.height_m for p in placed])
        roundest: list[_Placed] = []
        for k in _MULTIPLES:
            if k > 1 and not _is_round(k * step):
                continue
            chosen = [p for p in placed if _on_multiple(p.tick.height_m, k * step)]
            if not chosen:
                break
            roundest = chosen
            if self._spaced(chosen, spacing_px, with_boxes):
                return chosen
        return roundest[:1]

    def _spaced(self, chosen: list[_Placed], spacing_px: float, with_boxes: bool) -> bool:
        for a, b in zip(chosen, chosen[1:]):
            if math.hypot(b.centre.x() - a.centre.x(), b.centre.y() - a.centre.y()) < spacing_px:
                return False
            if with_boxes:
                pad = LABEL_PADDING_PX
                if self._label_box(a).adjusted(-pad, -pad, pad, pad).intersects(self._label_box(b)):
                    return False
        return True

    def _shown(self, placed: list[_Placed]) -> list[_Placed]:
        return self._thin(placed, TICK_SPACING_PX, with_boxes=False)

    def _labelled(self, shown: list[_Placed]) -> list[_Placed]:
        """Labels on drawn ticks only (at multiples of the drawn ticks' step), none over another curve's."""
        chosen = self._thin([p for p in shown if p.tick.label], LABEL_SPACING_PX, with_boxes=True)
        obstacles = self._obstacles()
        if not obstacles:
            return chosen
        origin = self.pos()
        pad = LABEL_PADDING_PX
        return [p for p in chosen if not any(
            self._label_box(p).translated(origin).adjusted(-pad, -pad, pad, pad).intersects(box)
            for box in obstacles)]

    def label_boxes(self) -> list[QRectF]:
        """The boxes of the labels drawn now, canvas pixels."""
        if not self._ticks or not self.isVisible():
            return []
        origin = self.pos()
        return [self._label_box(p).translated(origin) for p in self._labelled(self._shown(self._place()))]

    def _obstacles(self) -> list[QRectF]:
        """Canvas-pixel boxes this item's labels keep clear of: number discs, and the labels of the items
        ranked before it on the same canvas."""
        boxes = []
        items = _canvas_items(self._canvas)
        mine = items.index(self) if self in items else len(items)
        for i, item in enumerate(items):
            if item is self or not item.isVisible():
                continue
            if isinstance(item, NumberLabelItem):
                boxes.append(item.screen_box())
            elif (item.rank, i) < (self.rank, mine):
                boxes += item.label_boxes()
        return boxes

    # -- QgsMapCanvasItem ----------------------------------------------------------------
    def updatePosition(self):  # noqa: N802
        """Called by the canvas on extent changes: cover the ticks plus room for the labels."""
        if not self._ticks:
            self.setRect(QgsRectangle(0, 0, 0, 0))
            return
        xs = [t.point.x() for t in self._ticks]
        ys = [t.point.y() for t in self._ticks]
        margin = _MARGIN_PX * self._canvas.mapUnitsPerPixel()
        self.prepareGeometryChange()
        self.setRect(QgsRectangle(min(xs) - margin, min(ys) - margin, max(xs) + margin, max(ys) + margin))
        self.update()

    def paint(self, painter, option=None, widget=None):
        if not self._ticks:
            return
        painter.save()
        painter.setRenderHint(painter.Antialiasing, True)
        tick_pen = QPen(self._colour, 2.0)
        tick_pen.setCapStyle(Qt.PenCapStyle.FlatCap)
        shown = self._shown(self._place())
        painter.setPen(tick_pen)
        for p in shown:
            (nx, ny), c = p.normal, p.centre
            painter.drawLine(QPointF(c.x() - nx * TICK_HALF_LENGTH_PX, c.y() - ny * TICK_HALF_LENGTH_PX),
                             QPointF(c.x() + nx * TICK_HALF_LENGTH_PX, c.y() + ny * TICK_HALF_LENGTH_PX))
        labels = QPainterPath()
        for p in self._labelled(shown):
            box = self._label_box(p)
            labels.addText(QPointF(box.x(), box.y() + self._metrics.ascent()), self._font, p.tick.label)
        if not labels.isEmpty():
            halo = QPen(QColor(255, 255, 255, 230), 3.5)
            halo.setJoinStyle(Qt.PenJoinStyle.RoundJoin)
            painter.setPen(halo)
            painter.setBrush(Qt.BrushStyle.NoBrush)
            painter.drawPath(labels)
            painter.setPen(Qt.PenStyle.NoPen)
            painter.setBrush(QColor(20, 20, 20))
            painter.drawPath(labels)
        painter.restore()


class NumberLabelItem(QgsMapCanvasItem):
    """A number in a disc next to a map point: beside a marker (up and to the right), or beyond a curve's end
    (on the side away from its height labels).

    Args:
        canvas: the canvas.
        colour: the disc's colour.
        text: the number.
        point: the anchor, map coordinates of the canvas.
        outward: (dx, dy) in map units pointing away from the curve at its end (None: beside a marker).
    """

    def __init__(self, canvas, colour: QColor, text: str, point: QgsPointXY, outward=None):
        super().__init__(canvas)
        self._canvas = canvas
        self._colour = QColor(colour)
        self._text = str(text)
        self._point = QgsPointXY(point)
        self._outward = None if outward is None else (float(outward[0]), float(outward[1]))
        self._font = QFont()
        self._font.setPointSizeF(9.0)
        self._font.setBold(True)
        self.setZValue(35)
        self.updatePosition()
        _register(canvas, self)

    def text(self) -> str:
        return self._text

    def set_anchor(self, point: QgsPointXY, outward=None) -> None:
        """Move the number to another anchor (the curve was computed again)."""
        self._point = QgsPointXY(point)
        self._outward = None if outward is None else (float(outward[0]), float(outward[1]))
        self.updatePosition()

    def set_text(self, text: str) -> None:
        self._text = str(text)
        self.update()

    def set_colour(self, colour: QColor) -> None:
        self._colour = QColor(colour)
        self.update()

    def point(self) -> QgsPointXY:
        return QgsPointXY(self._point)

    def screen_centre(self) -> QPointF:
        """The disc's centre, canvas pixels."""
        anchor = self.toCanvasCoordinates(self._point)
        dx, dy = NUMBER_OFFSET_PX / math.sqrt(2.0), -NUMBER_OFFSET_PX / math.sqrt(2.0)
        if self._outward is not None:
            ahead = self.toCanvasCoordinates(QgsPointXY(self._point.x() + self._outward[0],
                                                        self._point.y() + self._outward[1]))
            ux, uy = ahead.x() - anchor.x(), ahead.y() - anchor.y()
            norm = math.hypot(ux, uy)
            if norm > 0 and math.isfinite(norm):
                ux, uy = ux / norm, uy / norm
                nx, ny = -uy, ux  # the side the height labels are on (HeightTicksItem: to the right)
                if nx < 0:
                    nx, ny = -nx, -ny
                dx = NUMBER_OFFSET_PX * ux - NUMBER_SIDE_PX * nx
                dy = NUMBER_OFFSET_PX * uy - NUMBER_SIDE_PX * ny
        return QPointF(anchor.x() + dx, anchor.y() + dy)

    def _half_width(self) -> float:
        metrics = QFontMetricsF(self._font)
        width = metrics.horizontalAdvance(self._text) if hasattr(metrics, "horizontalAdvance") \
            else metrics.width(self._text)
        return max(NUMBER_RADIUS_PX, width / 2.0 + 4.0)

    def screen_box(self) -> QRectF:
        """The disc's box, canvas pixels."""
        centre, half_w = self.screen_centre(), self._half_width()
        return QRectF(centre.x() - half_w, centre.y() - NUMBER_RADIUS_PX, 2 * half_w, 2 * NUMBER_RADIUS_PX)

    def updatePosition(self):  # noqa: N802
        margin = (NUMBER_OFFSET_PX + 3 * NUMBER_RADIUS_PX) * self._canvas.mapUnitsPerPixel()
        self.prepareGeometryChange()
        self.setRect(QgsRectangle(self._point.x() - margin, self._point.y() - margin,
                                  self._point.x() + margin, self._point.y() + margin))
        self.update()

    def paint(self, painter, option=None, widget=None):
        painter.save()
        painter.setRenderHint(painter.Antialiasing, True)
        box = self.screen_box().translated(-self.pos())
        painter.setPen(QPen(QColor(255, 255, 255), 1.5))
        painter.setBrush(self._colour)
        painter.drawRoundedRect(box, NUMBER_RADIUS_PX, NUMBER_RADIUS_PX)
        painter.setFont(self._font)
        painter.setPen(QColor(255, 255, 255))
        painter.drawText(box, int(Qt.AlignmentFlag.AlignCenter), self._text)
        painter.restore()
