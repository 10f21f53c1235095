"""The "Epipolar curve" map tool: it only collects points and emits signals.

One instance sits on the main map canvas (role SOURCE: hovering previews the
curve of the point under the mouse in the target image, a click keeps it or
starts a tie point) and one on the dock's target canvas (role TARGET: Shift +
move previews, Shift-click keeps the curve of a target point back in the source
image, a plain click places a tie point's target pixel).  Both pan the map with
a left-button drag and send Esc as :attr:`EpipolarMapTool.escaped`, Enter as
:attr:`~EpipolarMapTool.accepted` and Delete as :attr:`~EpipolarMapTool.deleted`.
The dock decides what a signal means; the controllers turn the points into
curves and tie points and draw them; see segment-reshape's tool for the pattern.
"""

from __future__ import annotations

from enum import Enum

from qgis.core import QgsApplication, QgsPointXY
from qgis.gui import QgsMapTool, QgsMapToolPan
from qgis.PyQt.QtCore import QCoreApplication, QPoint, Qt, pyqtSignal
from qgis.PyQt.QtGui import QCursor
from qgis.PyQt.QtWidgets import QApplication


class Role(Enum):
    """Which image the tool's canvas shows."""

    SOURCE = "source"  # the main map canvas: points -> curves in the target image
    TARGET = "target"  # the dock's canvas: Shift-clicked points -> curves back in the source image


class EpipolarMapTool(QgsMapToolPan):
    """Collects hover and click points (map coordinates of its canvas).

    Signals:
        hovered(QgsPointXY): the mouse moved to the point (SOURCE: always; TARGET: with Shift held).
        clicked(QgsPointXY): a left click without drag (TARGET: with Shift held only).
        placed(QgsPointXY): TARGET only: a left click without drag and without Shift.
        escaped(): Esc was pressed.
        accepted(): Enter (Return) was pressed.
        deleted(): Delete (or Backspace) was pressed.

    Attributes:
        zoom_on_double_click: TARGET only: a double click zooms in (QgsMapToolPan's way); off while plain
            clicks place tie points, where a double click is two clicks.
    """

    hovered = pyqtSignal(QgsPointXY)
    clicked = pyqtSignal(QgsPointXY)
    placed = pyqtSignal(QgsPointXY)
    escaped = pyqtSignal()
    accepted = pyqtSignal()
    deleted = pyqtSignal()

    def __init__(self, canvas, role: Role = Role.SOURCE):
        super().__init__(canvas)
        self.role = role
        self.zoom_on_double_click = True
        self._press_pos: QPoint | None = None
        self._panning = False
        self.setToolName(self.tr("Epipolar curve"))
        if role is Role.SOURCE:
            self._cursor = QgsApplication.getThemeCursor(QgsApplication.Cursor.CrossHair)
        else:
            self._cursor = QCursor(Qt.CursorShape.OpenHandCursor)
        self.setCursor(self._cursor)

    def tr(self, text: str) -> str:
        return QCoreApplication.translate("EpipolarMapTool", text)

    def flags(self):
        # no AllowZoomRect: Shift + drag would zoom and swallow our Shift-clicks
        return QgsMapTool.Flags()

    # -- events ---------------------------------------------------------------------
    def canvasPressEvent(self, e):  # noqa: N802
        if e.button() == Qt.MouseButton.LeftButton:
            self._press_pos = QPoint(e.pos())
            self._panning = False
        super().canvasPressEvent(e)

    def canvasMoveEvent(self, e):  # noqa: N802
        if e.buttons() & Qt.MouseButton.LeftButton:
            self._drag(e)
            return
        if self._wants(e):
            self.hovered.emit(QgsPointXY(e.mapPoint()))

    def canvasReleaseEvent(self, e):  # noqa: N802
        if e.button() != Qt.MouseButton.LeftButton:
            super().canvasReleaseEvent(e)
            return
        self._press_pos = None
        if self._panning or self.isDragging():
            self._panning = False
            super().canvasReleaseEvent(e)  # ends the pan
            return
        # a click: QgsMapToolPan would re-centre the map; we take the point instead
        self.canvas().setCursor(self._cursor)  # the press showed the closed hand
        if self._wants(e):
            self.clicked.emit(QgsPointXY(e.mapPoint()))
        elif self.role is Role.TARGET:
            self.placed.emit(QgsPointXY(e.mapPoint()))

    def canvasDoubleClickEvent(self, e):  # noqa: N802
        if self.role is Role.TARGET and self.zoom_on_double_click:
            super().canvasDoubleClickEvent(e)
        # SOURCE: a double click is two clicks (two kept curves), not a zoom

    def keyPressEvent(self, e):  # noqa: N802
        signal = {Qt.Key.Key_Escape: self.escaped, Qt.Key.Key_Return: self.accepted, Qt.Key.Key_Enter: self.accepted,
                  Qt.Key.Key_Delete: self.deleted, Qt.Key.Key_Backspace: self.deleted}.get(e.key())
        if signal is not None and not e.isAutoRepeat():
            signal.emit()
            e.accept()
            return
        super().keyPressEvent(e)

    # -- helpers --------------------------------------------------------------------
    def _wants(self, e) -> bool:
        return self.role is Role.SOURCE or bool(e.modifiers() & Qt.KeyboardModifier.ShiftModifier)

    def _drag(self, e) -> None:
        """Pan once the mouse has moved past the drag distance (a shaky click stays a click)."""
        if not self._panning and self._press_pos is not None:
            moved = (e.pos() - self._press_pos).manhattanLength()
            if moved < QApplication.startDragDistance():
                return
        self._panning = True
        super().canvasMoveEvent(e)
