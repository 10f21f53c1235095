"""Canvas items of the epipolar tool: height ticks with labels, and the rubber-band styles.

:class:`HeightTicksItem` paints short marks across a curve at round heights and a
text label at some of them.  It is given the tick positions in map coordinates
(computed by the controller through ``core``) and only converts them to screen
pixels when it paints, so ticks keep their on-screen length at every zoom level
and nothing is recomputed while the user zooms or pans.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from qgis.core import QgsPointXY, QgsRectangle, QgsWkbTypes
from qgis.gui import QgsMapCanvasItem, QgsRubberBand, QgsVertexMarker
from qgis.PyQt.QtCore import QPointF, Qt
from qgis.PyQt.QtGui import QColor, QFont, QFontMetricsF, QPainterPath, QPen

#: colours of the live (following the mouse) and the kept curves
LIVE_COLOUR = QColor(255, 196, 0)
KEPT_COLOUR = QColor(235, 40, 110)
#: on-screen sizes, px
TICK_HALF_LENGTH_PX = 6.0
LABEL_GAP_PX = 4.0
#: the margin the item's bounding box keeps around its ticks, px (labels are drawn inside it)
_MARGIN_PX = 140.0


@dataclass
class Tick:
    """One height mark: its point on the curve, the curve's direction there, and an optional label.

    Attributes:
        point: the tick's centre, map coordinates of the canvas.
        direction: (dx, dy) of the curve at the tick, map units (any length).
        label: the text painted next to the tick ("" for none).
        height_m: the height the tick marks.
    """

    point: QgsPointXY
    direction: tuple[float, float]
    label: str
    height_m: float


def make_rubber_band(canvas, colour: QColor, width: int = 2, dashed: bool = False) -> QgsRubberBand:
    """A line rubber band (explicit geometry type) in the given style."""
    band = QgsRubberBand(canvas, QgsWkbTypes.LineGeometry)
    band.setStrokeColor(colour)
    band.setWidth(int(width))
    if dashed:
        band.setLineStyle(Qt.DashLine)
    band.setZValue(20)
    return band


def make_marker(canvas, point: QgsPointXY, colour: QColor) -> QgsVertexMarker:
    """A cross-in-a-box marker at ``point`` (map coordinates of ``canvas``)."""
    marker = QgsVertexMarker(canvas)
    marker.setIconType(QgsVertexMarker.ICON_X)
    marker.setIconSize(14)
    marker.setPenWidth(3)
    marker.setColor(colour)
    marker.setCenter(point)
    marker.setZValue(30)
    return marker


class HeightTicksItem(QgsMapCanvasItem):
    """Ticks across a curve at round heights, with height labels at some of them."""

    def __init__(self, canvas, colour: QColor):
        super().__init__(canvas)
        self._canvas = canvas
        self._colour = QColor(colour)
        self._ticks: list[Tick] = []
        self._font = QFont()
        self._font.setPointSizeF(9.0)
        self._font.setBold(True)
        self.setZValue(25)

    # -- data -------------------------------------------------------------------------
    @property
    def ticks(self) -> list[Tick]:
        return list(self._ticks)

    def labels(self) -> list[str]:
        return [t.label for t in self._ticks if t.label]

    def set_ticks(self, ticks: list[Tick]) -> None:
        self._ticks = list(ticks)
        self.updatePosition()
        self.setVisible(bool(self._ticks))
        self.update()

    def clear(self) -> None:
        self.set_ticks([])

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

    def paint(self, painter, option=None, widget=None):
        if not self._ticks:
            return
        painter.save()
        painter.setRenderHint(painter.Antialiasing, True)
        origin = self.pos()
        tick_pen = QPen(self._colour, 2.0)
        tick_pen.setCapStyle(Qt.FlatCap)
        metrics = QFontMetricsF(self._font)
        labels = QPainterPath()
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
            painter.setPen(tick_pen)
            painter.drawLine(QPointF(centre.x() - nx * TICK_HALF_LENGTH_PX, centre.y() - ny * TICK_HALF_LENGTH_PX),
                             QPointF(centre.x() + nx * TICK_HALF_LENGTH_PX, centre.y() + ny * TICK_HALF_LENGTH_PX))
            if tick.label:
                reach = TICK_HALF_LENGTH_PX + LABEL_GAP_PX
                x = centre.x() + nx * reach
                y = centre.y() + ny * reach + metrics.ascent() / 2.0 - 1.0
                labels.addText(QPointF(x, y), self._font, tick.label)
        if not labels.isEmpty():
            halo = QPen(QColor(255, 255, 255, 230), 3.5)
            halo.setJoinStyle(Qt.RoundJoin)
            painter.setPen(halo)
            painter.setBrush(Qt.NoBrush)
            painter.drawPath(labels)
            painter.setPen(Qt.NoPen)
            painter.setBrush(QColor(20, 20, 20))
            painter.drawPath(labels)
        painter.restore()
