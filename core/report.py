"""HTML reports that look alike for every algorithm.

A report is a list of blocks (headings, paragraphs, tables, pictures) written
as one self-contained HTML file: pictures are embedded, so the file can be
moved or mailed on its own::

    rep = Report("SAR RPC fit", subtitle="S1A stripmap, VV")
    rep.add_key_values({"Check RMS row (px)": 2.1e-5})
    rep.add_table(["set", "RMS row (px)"], [["fit", 1e-5]], caption="Residuals")
    rep.add_png(png_bytes, caption="Residuals on the check grid")
    rep.write("report.html")
"""

from __future__ import annotations

import base64
import datetime as _dt
import html
import math
import os
from collections.abc import Mapping, Sequence
from pathlib import Path

from .io.outputs import atomic_output

__all__ = ["Report", "format_value"]

_CSS = """
body{font-family:"Segoe UI",Helvetica,Arial,sans-serif;margin:2em auto;max-width:1100px;
color:#222;line-height:1.45;padding:0 1em}
h1{font-size:1.6em;margin-bottom:.1em;color:#10375c}
h2{font-size:1.25em;border-bottom:2px solid #10375c;padding-bottom:.15em;margin-top:1.6em;color:#10375c}
.subtitle{color:#555;margin-top:0}
table{border-collapse:collapse;margin:.6em 0 1.2em 0;font-size:.92em}
th,td{border:1px solid #bbb;padding:.25em .6em;text-align:right}
td.num{white-space:nowrap}
th{background:#e8eef5}
td.text,th.text{text-align:left}
caption{caption-side:top;text-align:left;font-weight:600;padding-bottom:.3em}
figure{margin:1em 0}
figure img{max-width:100%;border:1px solid #ccc}
figcaption{color:#444;font-size:.9em}
.note{background:#fff8e1;border-left:4px solid #f0b400;padding:.4em .8em}
.error{background:#fdecea;border-left:4px solid #d32f2f;padding:.4em .8em}
footer{margin-top:3em;color:#777;font-size:.8em}
"""


def format_value(value, digits: int = 4, decimals: int | None = None) -> str:
    """Text for a table cell: numbers with sensible digits (or, with ``decimals``, floats with that many
    decimals, as a paper's table has them), others as given."""
    if value is None:
        return "–"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int):
        return f"{value:d}"
    if isinstance(value, float):
        if math.isnan(value):
            return "NaN"
        if math.isinf(value):
            return "∞" if value > 0 else "-∞"
        if decimals is not None:
            return f"{value:.{decimals}f}"
        if value == 0.0:
            return "0"
        magnitude = abs(value)
        if magnitude >= 1e6 or magnitude < 1e-3:
            return f"{value:.{digits - 1}e}"
        decimals = max(0, digits - 1 - int(math.floor(math.log10(magnitude))))
        return f"{value:.{min(decimals, 6)}f}"
    return str(value)


def _is_text(value) -> bool:
    return not isinstance(value, (int, float)) or isinstance(value, bool)


class Report:
    """A report under construction.

    Args:
        title: the report's title (the algorithm's name, typically).
        subtitle: one line under the title (the input, typically).
    """

    def __init__(self, title: str, subtitle: str | None = None):
        self.title = title
        self.subtitle = subtitle
        self._blocks: list[str] = []

    # -- blocks ---------------------------------------------------------------------
    def add_heading(self, text: str) -> None:
        self._blocks.append(f"<h2>{html.escape(text)}</h2>")

    def add_paragraph(self, text: str, kind: str | None = None) -> None:
        """A paragraph; ``kind`` may be ``"note"`` or ``"error"`` for a coloured box."""
        cls = f' class="{kind}"' if kind in ("note", "error") else ""
        self._blocks.append(f"<p{cls}>{html.escape(text)}</p>")

    def add_key_values(self, items: Mapping[str, object], caption: str | None = None) -> None:
        """A two-column table of named values."""
        rows = [[key, value] for key, value in items.items()]
        self.add_table(["", "value"], rows, caption=caption)

    def add_table(
        self,
        headers: Sequence[str],
        rows: Sequence[Sequence[object]],
        caption: str | None = None,
        digits: int = 4,
        decimals: int | None = None,
    ) -> None:
        """A table; numbers are right-aligned and formatted with ``digits`` digits (floats with ``decimals``
        decimals where given)."""
        parts = ["<table>"]
        if caption:
            parts.append(f"<caption>{html.escape(caption)}</caption>")
        first_text = rows[0] if rows else [""] * len(headers)
        head = "".join(
            f'<th class="{"text" if i == 0 or _is_text(first_text[i]) else "num"}">'
            f"{html.escape(str(h))}</th>"
            for i, h in enumerate(headers)
        )
        parts.append(f"<tr>{head}</tr>")
        for row in rows:
            cells = "".join(
                f'<td class="{"text" if _is_text(v) else "num"}">'
                f"{html.escape(format_value(v, digits, decimals))}</td>"
                for v in row
            )
            parts.append(f"<tr>{cells}</tr>")
        parts.append("</table>")
        self._blocks.append("".join(parts))

    def add_png(self, png: bytes | str | os.PathLike, caption: str | None = None) -> None:
        """A picture, embedded: PNG bytes or the path of a PNG file."""
        data = png if isinstance(png, bytes) else Path(png).read_bytes()
        if not data.startswith(b"\x89PNG"):
            raise ValueError("add_png needs PNG data")
        b64 = base64.b64encode(data).decode("ascii")
        cap = f"<figcaption>{html.escape(caption)}</figcaption>" if caption else ""
        self._blocks.append(f'<figure><img src="data:image/png;base64,{b64}" alt="">{cap}</figure>')

    # -- output ---------------------------------------------------------------------
    def to_html(self) -> str:
        sub = f'<p class="subtitle">{html.escape(self.subtitle)}</p>' if self.subtitle else ""
        stamp = _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
        body = "\n".join(self._blocks)
        return (
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<title>{html.escape(self.title)}</title><style>{_CSS}</style></head><body>"
            f"<h1>{html.escape(self.title)}</h1>{sub}\n{body}\n"
            f"<footer>SAR-Optical Stereo · written {stamp}</footer></body></html>\n"
        )

    def write(self, path: str | os.PathLike) -> Path:
        """Write the report (atomically) and return its path."""
        with atomic_output(path) as tmp:
            Path(tmp).write_text(self.to_html(), encoding="utf-8")
        return Path(path)
