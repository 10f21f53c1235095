"""Canvas items of the tie-point tool: the points with their residual vectors, and the suggested conjugate.

:class:`TiePointsItem` paints, on one canvas, every tie point as a cross in a
circle with its id, coloured by its state in the adjustment (used, rejected,
switched off, not adjusted), and its residual as an arrow from the point.
Residuals are a pixel or less, so the arrows are exaggerated: on the screen one
pixel of residual is :meth:`TiePointsItem.scale` screen pixels, a round factor
chosen so that the longest arrow of a used point is at most
:data:`ARROW_MAX_PX` long; the factor is written in a legend with a scale bar in
the canvas's lower left corner.  Rejected points' arrows are red and cut at
:data:`REJECTED_MAX_PX` (dashed where cut).

:class:`SuggestionItem` marks the conjugate the tool suggests: a circle with a
cross and a label with its score, to be accepted with Enter.

Both take map coordinates of their canvas (computed by the controller) and work
out screen positions at every paint, so zooming and panning need no update.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from qgis.core import QgsPointXY, QgsRectangle
from qgis.gui import QgsMapCanvasItem
from qgis.PyQt.QtCore import QPointF, QRectF, Qt
from qgis.PyQt.QtGui import QColor, QFont, QFontMetricsF, QPainterPath, QPen, QPolygonF

#: the colours of the points' states, of the selected point's ring and of the suggestion
STATE_COLOURS = {
    "used": QColor(0, 150, 255),
    "rejected": QColor(230, 30, 30),
    "off": QColor(150, 150, 150),
    "unadjusted": QColor(0, 150, 255),
}
SELECTED_COLOUR = QColor(255, 220, 0)
SUGGESTION_COLOUR = QColor(0, 220, 90)
#: the longest arrow of a used point, and the longest drawn arrow of a rejected one (screen px)
ARROW_MAX_PX = 60.0
REJECTED_MAX_PX = 150.0
#: the exaggeration factors (screen px per px of residual) to choose from
_SCALES = (1, 2, 5, 10, 20, 50, 100, 200, 500, 1000)
MARKER_RADIUS_PX = 6.0
SUGGESTION_RADIUS_PX = 13.0
_HALO = QColor(255, 255, 255, 235)
_DARK = QColor(20, 20, 20)


@dataclass
class PointMark:
    """One tie point as drawn on a canvas.

    Attributes:
        point: the point, map coordinates of the canvas.
        label: its id as text.
        state: ``used``, ``rejected``, ``off`` or ``unadjusted``.
        tip: map coordinates of the point moved by its residual (not exaggerated), or None (no arrow).
        residual_px: the residual's length, pixels of the canvas's image.
        selected: drawn with a ring.
    """

    point: QgsPointXY
    label: str
    state: str = "unadjusted"
    tip: QgsPointXY | None = None
    residual_px: float = math.nan
    selected: bool = False


def choose_scale(lengths_px) -> int:
    """The largest factor of :data:`_SCALES` that keeps the longest residual within ARROW_MAX_PX."""
    longest = max([v for v in lengths_px if math.isfinite(v)] + [0.0])
    if longest <= 0:
        return _SCALES[-1]
    fitting = [s for s in _SCALES if longest * s <= ARROW_MAX_PX]
    return fitting[-1] if fitting else _SCALES[0]


def _text_path(font: QFont, at: QPointF, text: str) -> QPainterPath:
    path = QPainterPath()
    path.addText(at, font, text)
    return path


def _draw_haloed(painter, path: QPainterPath, colour: QColor, halo: float = 3.5) -> None:
    pen = QPen(_HALO, halo)
    pen.setJoinStyle(Qt.PenJoinStyle.RoundJoin)
    painter.setPen(pen)
    painter.setBrush(Qt.BrushStyle.NoBrush)
    painter.drawPath(path)
    painter.setPen(Qt.PenStyle.NoPen)
    painter.setBrush(colour)
    painter.drawPath(path)


class _ScreenItem(QgsMapCanvasItem):
    """An item covering the whole visible map, so it can paint anywhere on the screen."""

    def __init__(self, canvas):
        super().__init__(canvas)
        self._canvas = canvas
        self.updatePosition()

    def updatePosition(self):  # noqa: N802
        extent = self._canvas.extent()
        if extent.isEmpty():
            extent = QgsRectangle(0, 0, 1, 1)
        self.prepareGeometryChange()
        self.setRect(extent)
        self.update()

    def _screen(self, point: QgsPointXY) -> QPointF:
        """Item coordinates (px) of a map point."""
        return self.toCanvasCoordinates(point) - self.pos()


class TiePointsItem(_ScreenItem):
    """The tie points of one canvas, their ids and exaggerated residual arrows, and the arrows' legend."""

    def __init__(self, canvas):
        self._marks: list[PointMark] = []
        self._scale = _SCALES[-1]
        self._font = QFont()
        self._font.setPointSizeF(9.0)
        self._font.setBold(True)
        self._metrics = QFontMetricsF(self._font)
        super().__init__(canvas)
        self.setZValue(40)
        self.legend_title = "residuals"  # set (translated) by the controller

    # -- data ---------------------------------------------------------------------------------
    def set_marks(self, marks: list[PointMark]) -> None:
        self._marks = list(marks)
        self._scale = choose_scale([m.residual_px for m in self._marks if m.state == "used" and m.tip is not None])
        self.setVisible(bool(self._marks))
        self.update()

    @property
    def marks(self) -> list[PointMark]:
        return list(self._marks)

    def scale(self) -> int:
        """Screen px per px of residual."""
        return self._scale

    def has_arrows(self) -> bool:
        return any(m.tip is not None for m in self._marks)

    def legend_text(self) -> str:
        return f"{self.legend_title} ×{self._scale}" if self.has_arrows() else ""

    def arrows(self) -> list[tuple[str, QPointF, QPointF, str, bool]]:
        """(label, start, end, state, cut) of every arrow drawn now; canvas pixels."""
        origin = self.pos()
        return [(m.label, a + origin, b + origin, m.state, cut) for m, a, b, cut in self._arrows()]

    def _arrows(self):
        out = []
        for mark in self._marks:
            if mark.tip is None or not math.isfinite(mark.residual_px):
                continue
            a, t = self._screen(mark.point), self._screen(mark.tip)
            dx, dy = t.x() - a.x(), t.y() - a.y()
            norm = math.hypot(dx, dy)
            if not (norm > 0 and math.isfinite(norm)):
                continue
            length = mark.residual_px * self._scale
            cut = mark.state == "rejected" and length > REJECTED_MAX_PX
            length = min(length, REJECTED_MAX_PX)
            out.append((mark, a, QPointF(a.x() + dx / norm * length, a.y() + dy / norm * length), cut))
        return out

    # -- painting ---------------------------------------------------------------------------------
    def paint(self, painter, option=None, widget=None):
        if not self._marks:
            return
        painter.save()
        painter.setRenderHint(painter.Antialiasing, True)
        for mark, a, b, cut in self._arrows():
            self._paint_arrow(painter, a, b, STATE_COLOURS.get(mark.state, STATE_COLOURS["used"]), cut)
        for mark in self._marks:
            self._paint_marker(painter, mark)
        if self.has_arrows():
            self._paint_legend(painter)
        painter.restore()

    @staticmethod
    def _paint_arrow(painter, a: QPointF, b: QPointF, colour: QColor, cut: bool) -> None:
        dx, dy = b.x() - a.x(), b.y() - a.y()
        norm = math.hypot(dx, dy)
        if norm < 1.0:
            return
        ux, uy = dx / norm, dy / norm
        head = min(9.0, 0.6 * norm)
        base = QPointF(b.x() - ux * head, b.y() - uy * head)
        wing = QPointF(-uy * head * 0.45, ux * head * 0.45)
        for pen_colour, width in ((_HALO, 4.5), (colour, 2.2)):
            pen = QPen(pen_colour, width)
            pen.setCapStyle(Qt.PenCapStyle.RoundCap)
            if cut and pen_colour is colour:
                pen.setStyle(Qt.PenStyle.DashLine)
            painter.setPen(pen)
            painter.drawLine(a, base)
        painter.setPen(QPen(_HALO, 1.5))
        painter.setBrush(colour)
        painter.drawPolygon(QPolygonF([b, base + wing, base - wing]))

    def _paint_marker(self, painter, mark: PointMark) -> None:
        c = self._screen(mark.point)
        colour = STATE_COLOURS.get(mark.state, STATE_COLOURS["used"])
        r = MARKER_RADIUS_PX
        if mark.selected:
            painter.setPen(QPen(SELECTED_COLOUR, 4.0))
            painter.setBrush(Qt.BrushStyle.NoBrush)
            painter.drawEllipse(c, r + 4.0, r + 4.0)
        for pen_colour, width in ((_HALO, 4.0), (colour, 2.0)):
            painter.setPen(QPen(pen_colour, width))
            painter.setBrush(Qt.BrushStyle.NoBrush)
            painter.drawEllipse(c, r, r)
            painter.drawLine(QPointF(c.x() - r - 3, c.y()), QPointF(c.x() - 2, c.y()))
            painter.drawLine(QPointF(c.x() + 2, c.y()), QPointF(c.x() + r + 3, c.y()))
            painter.drawLine(QPointF(c.x(), c.y() - r - 3), QPointF(c.x(), c.y() - 2))
            painter.drawLine(QPointF(c.x(), c.y() + 2), QPointF(c.x(), c.y() + r + 3))
        at = QPointF(c.x() + r + 3, c.y() - r - 1)
        _draw_haloed(painter, _text_path(self._font, at, mark.label), colour if mark.state != "off" else _DARK)

    def _paint_legend(self, painter) -> None:
        """A scale bar of one residual pixel (or the round share of it that fits) and the factor."""
        size = self._canvas.size()
        unit = 1.0
        while unit * self._scale > 120 and unit > 0.01:
            unit /= 10.0
        bar = unit * self._scale
        x0, y0 = 12.0 - self.pos().x(), size.height() - 14.0 - self.pos().y()
        text = f"{self.legend_title} ×{self._scale}: {unit:g} px"
        width = self._metrics.horizontalAdvance(text) if hasattr(self._metrics, "horizontalAdvance") \
            else self._metrics.width(text)
        box = QRectF(x0 - 6, y0 - self._metrics.height() - 10, max(width, bar) + 12, self._metrics.height() + 18)
        painter.setPen(Qt.PenStyle.NoPen)
        painter.setBrush(QColor(255, 255, 255, 215))
        painter.drawRoundedRect(box, 4, 4)
        pen = QPen(STATE_COLOURS["used"], 2.5)
        painter.setPen(pen)
        painter.drawLine(QPointF(x0, y0), QPointF(x0 + bar, y0))
        painter.drawLine(QPointF(x0, y0 - 3), QPointF(x0, y0 + 3))
        painter.drawLine(QPointF(x0 + bar, y0 - 3), QPointF(x0 + bar, y0 + 3))
        painter.setPen(_DARK)
        painter.setFont(self._font)
        painter.drawText(QPointF(x0, y0 - 6), text)


class SuggestionItem(_ScreenItem):
    """The suggested conjugate: a circle with a cross and a label (its score)."""

    def __init__(self, canvas):
        self._point: QgsPointXY | None = None
        self._text = ""
        self._font = QFont()
        self._font.setPointSizeF(9.0)
        self._font.setBold(True)
        self._metrics = QFontMetricsF(self._font)
        super().__init__(canvas)
        self.setZValue(45)
        self.setVisible(False)

    def set_suggestion(self, point: QgsPointXY, text: str) -> None:
        self._point = QgsPointXY(point)
        self._text = text
        self.setVisible(True)
        self.update()

    def clear(self) -> None:
        self._point = None
        self._text = ""
        self.setVisible(False)
        self.update()

    def point(self) -> QgsPointXY | None:
        return None if self._point is None else QgsPointXY(self._point)

    def text(self) -> str:
        return self._text

    def label_box(self) -> QRectF:
        """The label's box, canvas pixels (empty without a suggestion)."""
        if self._point is None:
            return QRectF()
        return self._label_box(self._screen(self._point)).translated(self.pos())

    def _label_box(self, c: QPointF) -> QRectF:
        width = self._metrics.horizontalAdvance(self._text) if hasattr(self._metrics, "horizontalAdvance") \
            else self._metrics.width(self._text)
        x = c.x() + SUGGESTION_RADIUS_PX + 6
        return QRectF(x, c.y() + SUGGESTION_RADIUS_PX * 0.4, width + 10, self._metrics.height() + 6)

    def paint(self, painter, option=None, widget=None):
        if self._point is None:
            return
        painter.save()
        painter.setRenderHint(painter.Antialiasing, True)
        c = self._screen(self._point)
        r = SUGGESTION_RADIUS_PX
        for pen_colour, width in ((_DARK, 4.5), (SUGGESTION_COLOUR, 2.5)):
            painter.setPen(QPen(pen_colour, width))
            painter.setBrush(Qt.BrushStyle.NoBrush)
            painter.drawEllipse(c, r, r)
            painter.drawLine(QPointF(c.x() - r - 6, c.y()), QPointF(c.x() - 4, c.y()))
            painter.drawLine(QPointF(c.x() + 4, c.y()), QPointF(c.x() + r + 6, c.y()))
            painter.drawLine(QPointF(c.x(), c.y() - r - 6), QPointF(c.x(), c.y() - 4))
            painter.drawLine(QPointF(c.x(), c.y() + 4), QPointF(c.x(), c.y() + r + 6))
        if self._text:
            box = self._label_box(c)
            painter.setPen(QPen(SUGGESTION_COLOUR.darker(150), 1.5))
            painter.setBrush(QColor(255, 255, 255, 230))
            painter.drawRoundedRect(box, 4, 4)
            painter.setPen(_DARK)
            painter.setFont(self._font)
            painter.drawText(box, int(Qt.AlignmentFlag.AlignCenter), self._text)
        painter.restore()
