"""Load the plugin's translation for the user's QGIS locale."""

from __future__ import annotations

from pathlib import Path

from qgis.core import QgsApplication
from qgis.PyQt.QtCore import QCoreApplication, QTranslator

I18N_DIR = Path(__file__).resolve().parents[1] / "i18n"
SLUG = "sar_optical_stereo"


def user_locale() -> str:
    """QGIS's locale (e.g. ``de`` or ``de_DE``), honouring the user's override."""
    try:
        return QgsApplication.locale() or ""
    except Exception:  # pragma: no cover - very old builds
        return ""


def translation_file(locale: str) -> Path | None:
    """The compiled translation for ``locale`` (full name first, then language)."""
    for name in (locale, locale.split("_")[0]):
        if name:
            path = I18N_DIR / f"{SLUG}_{name}.qm"
            if path.exists():
                return path
    return None


def install_translator(locale: str | None = None) -> QTranslator | None:
    """Install the translator for ``locale`` (default: the user's); None if there is none."""
    path = translation_file(user_locale() if locale is None else locale)
    if path is None:
        return None
    translator = QTranslator()
    if not translator.load(str(path)):
        return None
    QCoreApplication.installTranslator(translator)
    return translator


def remove_translator(translator: QTranslator | None) -> None:
    if translator is not None:
        QCoreApplication.removeTranslator(translator)
