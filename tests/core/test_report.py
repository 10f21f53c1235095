import base64
import math

import pytest

from sar_optical_stereo.core.report import Report, format_value

PNG_1PX = base64.b64decode(
    "iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mNk+M9QDwADhgGAWjR9awAAAABJRU5ErkJggg=="
)


@pytest.mark.parametrize("value, text", [
    (None, "–"), (True, "yes"), (3, "3"), (0.0, "0"), (1.23456, "1.235"), (123.456, "123.5"),
    (2.5e-5, "2.500e-05"), (float("nan"), "NaN"), (math.inf, "∞"), ("abc", "abc"),
])
def test_format_value(value, text):
    assert format_value(value) == text


def test_report_html_contains_tables_and_embedded_png(tmp_path):
    rep = Report("Title <x>", subtitle="sub")
    rep.add_heading("Residuals")
    rep.add_key_values({"RMS row (px)": 1.5e-5})
    rep.add_table(["set", "RMS (px)"], [["fit", 0.25], ["check", 0.5]], caption="Table 1")
    rep.add_png(PNG_1PX, caption="picture")
    rep.add_paragraph("careful", kind="note")
    path = rep.write(tmp_path / "r.html")
    text = path.read_text(encoding="utf-8")
    assert "Title &lt;x&gt;" in text
    assert "<caption>Table 1</caption>" in text
    assert "1.500e-05" in text and ">0.2500<" in text
    assert "data:image/png;base64," in text
    assert 'class="note"' in text
    assert [p.name for p in tmp_path.iterdir()] == ["r.html"]


def test_add_png_refuses_other_data():
    with pytest.raises(ValueError):
        Report("x").add_png(b"GIF89a")
