"""The tie-point part of the dock: the table, the adjustment's summary, the model and matching choices, the
heights of the points without h (a DEM, a constant height), files.

:class:`TiePointPanel` is widgets only: it shows the points and residuals it is
given (:meth:`TiePointPanel.show_points`) and reports what the user does in the
table through signals; the dock connects it to the
:class:`~.controller.TiePointController`.
"""

from __future__ import annotations

import math

from qgis.gui import QgsDoubleSpinBox, QgsMapLayerComboBox
from qgis.PyQt.QtCore import QCoreApplication, QEvent, QItemSelectionModel, Qt, pyqtSignal
from qgis.PyQt.QtGui import QBrush, QColor, QFont
from qgis.PyQt.QtWidgets import (
    QAbstractItemView,
    QComboBox,
    QHBoxLayout,
    QHeaderView,
    QLabel,
    QPushButton,
    QSizePolicy,
    QSpinBox,
    QTableWidget,
    QTableWidgetItem,
    QVBoxLayout,
    QWidget,
)

from ...core.adjustment import MODELS
from ...core.matching.conjugate import METHODS
from ...processing_provider.qgis_compat import LAYER_FILTER_RASTER
from .controller import DEFAULT_METHOD, DEFAULT_MODEL, DEFAULT_WINDOW, EDITABLE, heights_reason

#: the table's columns (key, decimals; None: not a number)
COLUMNS = (("id", None), ("enabled", None), ("ref_col", 2), ("ref_row", 2), ("tgt_col", 2), ("tgt_row", 2),
           ("h", 1), ("h_used", None), ("res_col", 2), ("res_row", 2), ("res", 2), ("state", None))
COLUMN = {key: i for i, (key, _) in enumerate(COLUMNS)}
_REJECTED_BACKGROUND = QColor(255, 222, 222)
_REJECTED_TEXT = QColor(190, 0, 0)
_OFF_TEXT = QColor(140, 140, 140)
_CONSTANT_TEXT = QColor(176, 84, 0)
_WARNING_STYLE = "QLabel { color: #b05400; }"
_ERROR_STYLE = "QLabel { color: #b00020; }"
#: Qt.UserRole slot of the id column holding the point's id
ID_ROLE = Qt.ItemDataRole.UserRole + 1
#: Qt.UserRole slot of the "h used" column holding where the height comes from ("tie point", "DEM", "constant")
HEIGHT_SOURCE_ROLE = Qt.ItemDataRole.UserRole + 2


class _NumberItem(QTableWidgetItem):
    """A cell showing a number with fixed decimals, edited as that number."""

    def __init__(self, value: float, decimals: int, editable: bool):
        super().__init__("" if not math.isfinite(value) else f"{round(value, decimals) + 0.0:.{decimals}f}")
        self.value = value
        self.setTextAlignment(int(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter))
        flags = Qt.ItemFlag.ItemIsSelectable | Qt.ItemFlag.ItemIsEnabled
        if editable:
            flags |= Qt.ItemFlag.ItemIsEditable
        self.setFlags(flags)


class TiePointPanel(QWidget):
    """The table of tie points and the controls below the target view.

    Signals:
        enabledToggled(int, bool): a point's "on" box was clicked.
        valueEdited(int, str, float): a point's pixel or height was typed in (field name, value).
        deleteRequested(list): Del in the table or the Delete button (the selected points' ids).
        currentChanged(object): the selected point's id (None: no row selected).
    """

    enabledToggled = pyqtSignal(int, bool)  # noqa: N815
    valueEdited = pyqtSignal(int, str, float)  # noqa: N815
    deleteRequested = pyqtSignal(list)  # noqa: N815
    currentChanged = pyqtSignal(object)  # noqa: N815

    def __init__(self, parent=None):
        super().__init__(parent)
        self._filling = False
        self._build()

    def tr(self, text: str) -> str:
        return QCoreApplication.translate("TiePointPanel", text)

    def _build(self) -> None:
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.setSpacing(4)
        options = QHBoxLayout()
        options.addWidget(QLabel(self.tr("Adjustment model"), self))
        self.model_combo = QComboBox(self)
        for name in MODELS:
            self.model_combo.addItem(name, name)
        self.model_combo.setCurrentIndex(self.model_combo.findData(DEFAULT_MODEL))
        self.model_combo.setToolTip(self.tr(
            "The correction of the target image's model: shift (2 coefficients), shift_drift (a shift and a drift "
            "with the image row, 4) or affine (6); computed again after every change"))
        options.addWidget(self.model_combo)
        options.addSpacing(12)
        options.addWidget(QLabel(self.tr("Suggest by"), self))
        self.method_combo = QComboBox(self)
        for name in METHODS:
            self.method_combo.addItem(name, name)
        self.method_combo.setCurrentIndex(self.method_combo.findData(DEFAULT_METHOD))
        self.method_combo.setToolTip(self.tr(
            "How the suggested conjugate is scored along the epipolar curve: mutual information (mi), a "
            "descriptor of oriented gradients (cfog) or both"))
        options.addWidget(self.method_combo)
        options.addWidget(QLabel(self.tr("window"), self))
        self.window_spin = QSpinBox(self)
        self.window_spin.setRange(7, 201)
        self.window_spin.setSingleStep(2)
        self.window_spin.setValue(DEFAULT_WINDOW)
        self.window_spin.setSuffix(self.tr(" px"))
        self.window_spin.setToolTip(self.tr("Side of the source image's window compared along the curve "
                                            "(odd number of pixels)"))
        options.addWidget(self.window_spin)
        options.addStretch(1)
        layout.addLayout(options)

        heights = QHBoxLayout()
        reason = heights_reason()
        self.heights_label = QLabel(self.tr("Heights of points without h:"), self)
        self.heights_label.setToolTip(reason)
        heights.addWidget(self.heights_label)
        heights.addWidget(QLabel(self.tr("DEM"), self))
        self.dem_combo = QgsMapLayerComboBox(self)
        self.dem_combo.setFilters(LAYER_FILTER_RASTER)
        self.dem_combo.setAllowEmptyLayer(True)
        self.dem_combo.setLayer(None)
        self.dem_combo.setToolTip(self.tr("A DEM (a raster layer; its vertical datum as the file declares it, else "
                                          "EGM96) gives the heights of the points without h; empty: none. {why}"
                                          ).format(why=reason))
        self.dem_combo.setMinimumContentsLength(12)
        heights.addWidget(self.dem_combo, 2)
        heights.addWidget(QLabel(self.tr("else"), self))
        self.height_spin = QgsDoubleSpinBox(self)
        self.height_spin.setRange(-1000.0, 10000.0)
        self.height_spin.setDecimals(1)
        self.height_spin.setSingleStep(10.0)
        self.height_spin.setSuffix(self.tr(" m"))
        self.height_spin.setShowClearButton(False)
        self.height_spin.setKeyboardTracking(False)  # adjusts once the height is typed, not at every digit
        self.height_spin.setToolTip(self.tr("The constant height (m above the WGS84 ellipsoid) of the points with "
                                            "neither an h nor the DEM under them; at first the middle of the "
                                            "heights above. {why}").format(why=reason))
        heights.addWidget(self.height_spin, 1)
        heights.addStretch(1)
        layout.addLayout(heights)
        self.heights_warning = QLabel(self)
        self.heights_warning.setWordWrap(True)
        self.heights_warning.setStyleSheet(_WARNING_STYLE)
        self.heights_warning.setVisible(False)
        layout.addWidget(self.heights_warning)

        self.table = QTableWidget(0, len(COLUMNS), self)
        headers = {
            "id": (self.tr("ID"), self.tr("The tie point's number")),
            "enabled": (self.tr("On"), self.tr("Used by the adjustment (switched off points are kept)")),
            "ref_col": (self.tr("Ref col"), self.tr("Column in the reference (source) image, px")),
            "ref_row": (self.tr("Ref row"), self.tr("Row in the reference (source) image, px")),
            "tgt_col": (self.tr("Tgt col"), self.tr("Column in the target image, px")),
            "tgt_row": (self.tr("Tgt row"), self.tr("Row in the target image, px")),
            "h": (self.tr("h (m)"), self.tr("The point's own height, m above the WGS84 ellipsoid: typed in "
                                            "(double-click the cell) or loaded from a file; empty: the DEM's or "
                                            "the constant height is used. {why}").format(why=heights_reason())),
            "h_used": (self.tr("h used (m)"), self.tr("The height the adjustment takes for the point, m above the "
                                                      "WGS84 ellipsoid, and where it comes from: own (the point's "
                                                      "h), DEM, or constant (the constant height)")),
            "res_col": (self.tr("Res col"), self.tr("Residual in the target image, columns (px): observed "
                                                    "minus adjusted")),
            "res_row": (self.tr("Res row"), self.tr("Residual in the target image, rows (px)")),
            "res": (self.tr("Res (px)"), self.tr("Length of the residual, px of the target image")),
            "state": (self.tr("State"), self.tr("used, rejected (as an outlier) or off")),
        }
        for i, (key, _) in enumerate(COLUMNS):
            text, tip = headers[key]
            item = QTableWidgetItem(text)
            item.setToolTip(tip)
            self.table.setHorizontalHeaderItem(i, item)
        self.table.verticalHeader().setVisible(False)
        self.table.verticalHeader().setDefaultSectionSize(self.fontMetrics().height() + 6)
        self.table.setSelectionBehavior(QAbstractItemView.SelectionBehavior.SelectRows)
        self.table.setSelectionMode(QAbstractItemView.SelectionMode.ExtendedSelection)
        self.table.setEditTriggers(QAbstractItemView.EditTrigger.DoubleClicked
                                   | QAbstractItemView.EditTrigger.EditKeyPressed)
        self.table.setAlternatingRowColors(True)
        header = self.table.horizontalHeader()
        header.setSectionResizeMode(QHeaderView.ResizeMode.Stretch)
        for key in ("id", "enabled"):
            header.setSectionResizeMode(COLUMN[key], QHeaderView.ResizeMode.ResizeToContents)
        for key in ("h_used", "state"):  # "557.2 constant" whole
            header.setSectionResizeMode(COLUMN[key], QHeaderView.ResizeMode.ResizeToContents)
        self.table.setMinimumHeight(96)  # the header and a few rows (it scrolls): room for the view above
        self.table.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Expanding)
        self.table.itemChanged.connect(self._item_changed)
        self.table.itemSelectionChanged.connect(self._selection_changed)
        self.table.installEventFilter(self)  # Del deletes the selected rows
        layout.addWidget(self.table, 1)

        self.summary_label = QLabel(self)
        self.summary_label.setWordWrap(True)
        self.summary_label.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        font = QFont(self.summary_label.font())
        font.setBold(True)
        self.summary_label.setFont(font)
        self.summary_label.setSizePolicy(QSizePolicy.Policy.Preferred, QSizePolicy.Policy.Minimum)
        layout.addWidget(self.summary_label)

        self.path_label = QLabel(self)  # one line: a long path is elided at its start (the whole in the tooltip)
        self.path_label.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        self.path_label.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Fixed)
        self._path = None
        layout.addWidget(self.path_label)

        buttons = QHBoxLayout()
        self.accept_button = QPushButton(self.tr("Accept (Enter)"), self)
        self.accept_button.setToolTip(self.tr("Accept the suggested conjugate of the point clicked in the source "
                                              "image (Enter on a map does the same)"))
        self.delete_button = QPushButton(self.tr("Delete"), self)
        self.delete_button.setToolTip(self.tr("Delete the selected tie points (Del)"))
        self.find_button = QPushButton(self.tr("Find automatically"), self)
        self.find_button.setToolTip(self.tr("Find tie points over the whole pair without clicking (as "
                                            "sarstereo:tiepoints: structure windows for a SAR image, else SIFT "
                                            "features; the heights above, and the DEM where chosen) and add them "
                                            "to the table"))
        self.load_button = QPushButton(self.tr("Load…"), self)
        self.load_button.setToolTip(self.tr("Load tie points from a GeoPackage or a CSV file (fields ref_col, "
                                            "ref_row, tgt_col, tgt_row; id, enabled, h); they take the place of "
                                            "the table's points"))
        self.save_as_button = QPushButton(self.tr("Save as…"), self)
        self.save_as_button.setToolTip(self.tr("Write the tie points to another GeoPackage and go on writing "
                                               "there"))
        self.export_button = QPushButton(self.tr("Export CSV…"), self)
        self.export_button.setToolTip(self.tr("Write the tie points to a CSV file (with their ground points)"))
        self.run_button = QPushButton(self.tr("Run adjustment…"), self)
        self.run_button.setToolTip(self.tr("Open the Processing algorithm Block adjustment with these images, tie "
                                           "points, model and heights of the points without h (DEM, constant "
                                           "height): it writes the target image with the corrected RPC"))
        for button in (self.accept_button, self.delete_button, self.find_button):
            buttons.addWidget(button)
        buttons.addStretch(1)
        for button in (self.load_button, self.save_as_button, self.export_button, self.run_button):
            buttons.addWidget(button)
        layout.addLayout(buttons)
        self.accept_button.setEnabled(False)
        self.delete_button.setEnabled(False)
        self.delete_button.clicked.connect(self.request_delete)

    # -- showing ---------------------------------------------------------------------------------------
    def show_points(self, points, residuals, heights=None) -> None:
        """Fill the table: ``residuals(id)`` gives (res col, res row, length, state) of a point, ``heights(id)``
        (height, source) the adjustment took for it (TiePointController.height_used)."""
        selected = set(self.selected_ids())
        self._filling = True
        self.table.blockSignals(True)
        try:
            self.table.setRowCount(len(points))
            for r, p in enumerate(points):
                res_col, res_row, length, state = residuals(p.id)
                used = heights(p.id) if heights is not None else (math.nan, "")
                self._fill_row(r, p, res_col, res_row, length, state, used)
            self.table.clearSelection()
            for r, p in enumerate(points):
                if p.id in selected:
                    self._select_more(r)
        finally:
            self.table.blockSignals(False)
            self._filling = False
        self.delete_button.setEnabled(bool(self.selected_ids()))

    def _select_more(self, row: int) -> None:
        index = self.table.model().index(row, 0)
        self.table.selectionModel().select(
            index, QItemSelectionModel.SelectionFlag.Select | QItemSelectionModel.SelectionFlag.Rows)

    def _fill_row(self, r: int, p, res_col: float, res_row: float, length: float, state: str,
                  used: tuple = (math.nan, "")) -> None:
        id_item = QTableWidgetItem(str(p.id))
        id_item.setData(ID_ROLE, p.id)
        id_item.setFlags(Qt.ItemFlag.ItemIsSelectable | Qt.ItemFlag.ItemIsEnabled)
        id_item.setTextAlignment(int(Qt.AlignmentFlag.AlignCenter))
        tip = self.tr("placed: {how}").format(how=self._placed_text(p.placed))
        if math.isfinite(p.score):
            tip += self.tr(", score {score:.3f}").format(score=p.score)
        id_item.setToolTip(tip)
        self.table.setItem(r, COLUMN["id"], id_item)
        on = QTableWidgetItem()
        on.setFlags(Qt.ItemFlag.ItemIsSelectable | Qt.ItemFlag.ItemIsEnabled | Qt.ItemFlag.ItemIsUserCheckable)
        on.setCheckState(Qt.CheckState.Checked if p.enabled else Qt.CheckState.Unchecked)
        self.table.setItem(r, COLUMN["enabled"], on)
        values = {"ref_col": p.ref_col, "ref_row": p.ref_row, "tgt_col": p.tgt_col, "tgt_row": p.tgt_row, "h": p.h,
                  "res_col": res_col, "res_row": res_row, "res": length}
        for key, decimals in COLUMNS:
            if decimals is None:
                continue
            item = _NumberItem(values[key], decimals, key in EDITABLE)
            self.table.setItem(r, COLUMN[key], item)
        state_text = {"used": self.tr("used"), "rejected": self.tr("✗ rejected"), "off": self.tr("off"),
                      "": ""}.get(state, state)
        state_item = QTableWidgetItem(state_text)
        state_item.setFlags(Qt.ItemFlag.ItemIsSelectable | Qt.ItemFlag.ItemIsEnabled)
        self.table.setItem(r, COLUMN["state"], state_item)
        tip = self._height_tip(p, *used)
        self.table.item(r, COLUMN["h"]).setToolTip(tip)
        self._fill_height_used(r, p, *used, tip)
        for c in range(len(COLUMNS)):
            item = self.table.item(r, c)
            if state == "rejected":
                item.setBackground(QBrush(_REJECTED_BACKGROUND))
                if c >= COLUMN["res_col"]:
                    item.setForeground(QBrush(_REJECTED_TEXT))
                    font = item.font()
                    font.setBold(True)
                    item.setFont(font)
            elif not p.enabled:
                item.setForeground(QBrush(_OFF_TEXT))

    def _fill_height_used(self, r: int, p, used: float, source: str, tip: str) -> None:
        """The "h used" cell: the height the adjustment took and its source (own, DEM, constant)."""
        names = {"tie point": self.tr("own"), "DEM": self.tr("DEM"), "constant": self.tr("constant")}
        text = "" if not math.isfinite(used) else f"{round(used, 1) + 0.0:.1f} {names.get(source, source)}"
        item = QTableWidgetItem(text)
        item.setFlags(Qt.ItemFlag.ItemIsSelectable | Qt.ItemFlag.ItemIsEnabled)
        item.setTextAlignment(int(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter))
        item.setData(HEIGHT_SOURCE_ROLE, source)
        item.setToolTip(tip)
        if source == "constant" and p.enabled:
            item.setForeground(QBrush(_CONSTANT_TEXT))
            font = item.font()
            font.setItalic(True)
            item.setFont(font)
        elif not p.enabled:
            item.setForeground(QBrush(_OFF_TEXT))
        self.table.setItem(r, COLUMN["h_used"], item)

    def show_heights_warning(self, text: str) -> None:
        """The warning under the heights' choice ("" hides it)."""
        self.heights_warning.setText(text)
        self.heights_warning.setVisible(bool(text))
        self._fit_labels()

    def _height_tip(self, p, used: float, source: str) -> str:
        if math.isfinite(p.h):
            tip = self.tr("Its own height: {h:.2f} m (ellipsoidal).").format(h=p.h)
        elif source == "DEM":
            tip = self.tr("No height of its own (double-click to type one): the adjustment takes the DEM's, "
                          "{h:.2f} m.").format(h=used)
        elif source == "constant":
            tip = self.tr("No height of its own (double-click to type one): the adjustment takes the constant "
                          "height, {h:.2f} m.").format(h=used)
        else:
            tip = self.tr("No height of its own (double-click to type one).")
        if math.isfinite(getattr(p, "h_curve", math.nan)):
            tip += " " + self.tr("On its epipolar curve at {h:.2f} m: for information only, the adjustment never "
                                 "uses it.").format(h=p.h_curve)
        return tip

    def _placed_text(self, placed: str) -> str:
        return {"suggestion": self.tr("the suggestion accepted"), "hand": self.tr("by hand"),
                "file": self.tr("loaded from a file"), "edited": self.tr("moved or typed in")}.get(placed, placed)

    def show_summary(self, summary: dict) -> None:
        """The adjustment's figures (TiePointController.summary) under the table."""
        if summary.get("error"):
            text = self.tr("Adjustment ({model}): {error}").format(model=summary["model"], error=summary["error"])
            error = True
        elif "rms_px" not in summary:
            text = self.tr("No tie points yet: click a point of the source image on the map.")
            error = False
        else:
            rejected = summary["rejected"]
            text = self.tr("{model}: RMS {rms:.2f} px · {used} used, {n_rej} rejected{ids} · bias at the image "
                           "centre {bc:+.2f}, {br:+.2f} px (col, row)").format(
                model=summary["model"], rms=summary["rms_px"], used=summary["n_used"], n_rej=len(rejected),
                ids=f" ({', '.join(rejected)})" if rejected else "", bc=summary["bias_col_px"],
                br=summary["bias_row_px"])
            if math.isfinite(summary.get("sigma0_px", math.nan)):
                text += self.tr(" · σ0 {s:.2f} px").format(s=summary["sigma0_px"])
            counts = summary.get("heights", {})
            parts = [(self.tr("{n} own"), counts.get("tie point", 0)), (self.tr("{n} DEM"), counts.get("DEM", 0)),
                     (self.tr("{n} constant"), counts.get("constant", 0))]
            parts = [part.format(n=n) for part, n in parts if n]
            if parts:
                text += self.tr(" · heights: {parts}").format(parts=", ".join(parts))
            error = False
        self.summary_label.setText(text)
        self.summary_label.setStyleSheet(_ERROR_STYLE if error else "")
        self._fit_labels()
        self.summary_label.setToolTip(summary.get("description", "") + "\n".join([""] + summary.get("notes", [])))

    def _fit_labels(self) -> None:
        """Word-wrapped labels ask for the height their text takes at their width: the layout (and the dock's
        splitter) then makes room for them instead of laying them over the table's last rows."""
        width = max(self.contentsRect().width(), 200)  # the labels span the panel (no margins)
        self._show_path_text(width)
        for label in (self.summary_label, self.heights_warning):
            before = label.minimumHeight()
            label.setMinimumHeight(0)  # QLabel.heightForWidth never answers less than the minimum height
            needed = max(label.heightForWidth(width), 0) if label.text() else 0
            label.setMinimumHeight(before)
            if needed != before:
                label.setMinimumHeight(needed)

    def _show_path_text(self, width: int) -> None:
        """The table's file on one line: its path elided at the start where it is too long (the file name stays)."""
        if not self._path:
            self.path_label.setText(self.tr("Not saved: no tie point table (choose two images).") if self._path == ""
                                    else "")
            return
        text = self.tr("Saved as they are made to: {path}")
        prefix = text.split("{path}")[0]
        if not self.isVisible():  # not laid out yet: the whole path (elided once the panel has its width)
            self.path_label.setText(text.format(path=self._path))
            return
        metrics = self.path_label.fontMetrics()
        room = max(width - metrics.horizontalAdvance(prefix) - 8, 40)
        self.path_label.setText(text.format(path=metrics.elidedText(self._path, Qt.TextElideMode.ElideLeft, room)))

    def resizeEvent(self, event):  # noqa: N802
        super().resizeEvent(event)
        self._fit_labels()

    def show_path(self, path: str) -> None:
        self._path = path
        self.path_label.setToolTip(path)
        self._fit_labels()
        for button in (self.load_button, self.save_as_button, self.export_button, self.run_button):
            button.setEnabled(bool(path))

    # -- what the user does in the table ---------------------------------------------------------------------
    def selected_ids(self) -> list[int]:
        rows = sorted({index.row() for index in self.table.selectionModel().selectedRows()})
        return [self.table.item(r, COLUMN["id"]).data(ID_ROLE) for r in rows if self.table.item(r, COLUMN["id"])]

    def select_id(self, point_id) -> None:
        """Select the row of this point (None: no row), without reporting it."""
        self.table.blockSignals(True)
        try:
            self.table.clearSelection()
            for r in range(self.table.rowCount()):
                if self.table.item(r, COLUMN["id"]).data(ID_ROLE) == point_id:
                    self.table.selectRow(r)
                    self.table.scrollToItem(self.table.item(r, 0))
        finally:
            self.table.blockSignals(False)
        self.delete_button.setEnabled(bool(self.selected_ids()))

    def row_of(self, point_id: int) -> int:
        for r in range(self.table.rowCount()):
            if self.table.item(r, COLUMN["id"]).data(ID_ROLE) == point_id:
                return r
        return -1

    def eventFilter(self, watched, event):  # noqa: N802
        if watched is self.table and event.type() == QEvent.Type.KeyPress \
                and event.key() in (Qt.Key.Key_Delete, Qt.Key.Key_Backspace) \
                and self.table.state() != QAbstractItemView.State.EditingState:
            self.request_delete()
            return True
        return super().eventFilter(watched, event)

    def request_delete(self) -> None:
        ids = self.selected_ids()
        if ids:
            self.deleteRequested.emit(ids)

    def _item_changed(self, item: QTableWidgetItem) -> None:
        if self._filling:
            return
        id_item = self.table.item(item.row(), COLUMN["id"])
        if id_item is None:
            return
        point_id = id_item.data(ID_ROLE)
        key = COLUMNS[item.column()][0]
        if key == "enabled":
            self.enabledToggled.emit(point_id, item.checkState() == Qt.CheckState.Checked)
            return
        if key in EDITABLE:
            text = item.text().strip().replace(",", ".")
            try:
                value = float(text) if text else math.nan
            except ValueError:
                value = None
            if value is None:
                old = getattr(item, "value", math.nan)
                self.table.blockSignals(True)
                item.setText("" if not math.isfinite(old) else f"{old:.{COLUMNS[item.column()][1]}f}")
                self.table.blockSignals(False)
                return
            self.valueEdited.emit(point_id, key, value)

    def _selection_changed(self) -> None:
        ids = self.selected_ids()
        self.delete_button.setEnabled(bool(ids))
        self.currentChanged.emit(ids[0] if len(ids) == 1 else None)
