"""Ready for Qt 6 (QGIS 4) as far as QGIS 3.22 allows: enums fully scoped, Qt only through qgis.PyQt, and the
values that moved between QGIS 3.22 and 3.40 taken from processing_provider/qgis_compat.py."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest
from qgis.core import Qgis, QgsRasterLayer, QgsSingleBandGrayRenderer
from qgis.PyQt import QtCore, QtGui, QtWidgets
from qgis.PyQt.QtCore import QVariant

from sar_optical_stereo.processing_provider import qgis_compat

REPO = Path(__file__).resolve().parents[2]
SOURCES = ["__init__.py", "plugin", "processing_provider", "tests", "tools", "benchmarks"]


def _python_files():
    for name in SOURCES:
        path = REPO / name
        yield from ([path] if path.is_file() else sorted(path.rglob("*.py")))


def _namespaces():
    import qgis.core
    import qgis.gui

    return [QtCore, QtGui, QtWidgets, qgis.core, qgis.gui]


def unscoped_enums(path: Path) -> list[str]:
    """``Class.Member`` where Member is a value of an enum ``Class.Enum`` and ``Class.Enum.Member`` works
    on this QGIS: what Qt 6's PyQt refuses (it knows only the scoped form)."""
    namespaces = _namespaces()
    found = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if not (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name)):
            continue
        owner = next((getattr(ns, node.value.id) for ns in namespaces if hasattr(ns, node.value.id)), None)
        if not isinstance(owner, type):
            continue
        value = getattr(owner, node.attr, None)
        if value is None or isinstance(value, (bool, float, str)) or callable(value) and not isinstance(value, int):
            continue
        enum_name = type(value).__name__
        if enum_name in (node.attr, "int") or isinstance(value, type):
            continue
        enum = getattr(owner, enum_name, None)
        if enum is not None and getattr(enum, node.attr, None) is not None:
            found.append(f"{path.relative_to(REPO)}:{node.lineno}: {node.value.id}.{node.attr} -> "
                         f"{node.value.id}.{enum_name}.{node.attr}")
    return found


def test_enums_are_scoped_wherever_this_qgis_has_the_scoped_form():
    found = [hit for path in _python_files() for hit in unscoped_enums(path)]
    assert found == [], "\n".join(found)


def test_the_checker_finds_an_unscoped_enum(tmp_path):
    sample = REPO / "tests" / "_unscoped_sample.py"
    sample.write_text("from qgis.PyQt.QtCore import Qt\nA = Qt.AlignLeft\nB = Qt.AlignmentFlag.AlignLeft\n")
    try:
        assert unscoped_enums(sample) == ["tests/_unscoped_sample.py:2: Qt.AlignLeft -> Qt.AlignmentFlag.AlignLeft"]
    finally:
        sample.unlink()


def test_qt_only_through_qgis_pyqt():
    bad = []
    for path in _python_files():
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else \
                [node.module or ""] if isinstance(node, ast.ImportFrom) else []
            bad += [f"{path.relative_to(REPO)}:{node.lineno}: {n}" for n in names if n.split(".")[0] in
                    ("PyQt5", "PyQt6", "PySide2", "PySide6", "sip")]
    assert bad == [], bad


@pytest.mark.parametrize("name", sorted(qgis_compat.MOVED))
def test_each_moved_value_is_the_one_this_qgis_uses(name):
    new, owner, old = qgis_compat.MOVED[name]
    value = getattr(qgis_compat, name)
    enum_name, member = new.split(".")
    enum = getattr(Qgis, enum_name, None)
    if enum is not None and hasattr(enum, member):  # QGIS >= 3.36: the Qgis enum itself
        assert value is getattr(enum, member) or value == getattr(enum, member)
        assert Qgis.QGIS_VERSION_INT >= 33400
    else:  # QGIS 3.22: the class member
        assert value == getattr(owner, old) and Qgis.QGIS_VERSION_INT < 33600
    # the same number either way, where this QGIS still has the old name (3.40 keeps it as an alias)
    if hasattr(owner, old):
        assert int(getattr(value, "value", value)) == int(getattr(getattr(owner, old), "value", getattr(owner, old)))


@pytest.mark.parametrize("kind, type_name", [(QVariant.Type.Double, "double"), (QVariant.Type.Int, "int"),
                                             (QVariant.Type.Bool, "bool"), (QVariant.Type.String, "QString"),
                                             (QVariant.Type.LongLong, "qlonglong")])
def test_new_field_has_the_type_asked_for(kind, type_name):
    import warnings

    from qgis.PyQt.QtCore import QMetaType

    with warnings.catch_warnings():
        warnings.simplefilter("error", DeprecationWarning)  # QGIS 3.40: the QVariant constructor is deprecated
        made = qgis_compat.new_field("f", kind)
    assert made.name() == "f" and QMetaType.typeName(int(made.type())) == type_name


def test_grey_band_of_a_single_band_layer(tmp_path):
    from osgeo import gdal

    path = tmp_path / "two.tif"
    gdal.GetDriverByName("GTiff").Create(str(path), 4, 4, 2).FlushCache()
    layer = QgsRasterLayer(str(path), "two")
    renderer = QgsSingleBandGrayRenderer(layer.dataProvider(), 2)
    assert qgis_compat.grey_band(renderer) == 2
