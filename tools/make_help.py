"""Build the HTML help pages of the algorithms from README.md (``make help-pages``, ``make setup``, the package).

One page per algorithm (``resources/help/<name>.html``: its README section, ``<a id="sarstereo-<name>">``
up to the next section) and one for the shipped model (``sar_optical_stereo.html``), plus for each algorithm
the section's first parameter table alone (``<name>.table.html``, one line), which the dialog's help panel
shows under the algorithm's own text.  The pages are self-contained (inline style; images left out), so the
Help button opens them from the plugin folder, offline.

The converter knows the subset of Markdown the README uses: ATX headings, paragraphs, pipe tables, bulleted
and numbered lists, fenced code blocks, inline code, bold, italics, links and raw HTML anchors.  It is ours, so
the build needs no Markdown package.
"""

from __future__ import annotations

import argparse
import html
import re
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
README = REPO / "README.md"
OUT = REPO / "resources" / "help"
#: the README heading of the shipped model's section (its page is sar_optical_stereo.html)
MODEL_HEADING = "## The shipped model `sarstereo:sar_optical_stereo`"
STYLE = ("body{font-family:sans-serif;max-width:60em;margin:1em auto;padding:0 1em;line-height:1.4}"
         "table{border-collapse:collapse;margin:.5em 0}th,td{border:1px solid #bbb;padding:.2em .5em;"
         "vertical-align:top;text-align:left}th{background:#eee}code{background:#f3f3f3;padding:0 .2em}"
         "pre{background:#f3f3f3;padding:.5em;overflow:auto}")

_ANCHOR = re.compile(r'^<a id="sarstereo-([a-z0-9_]+)"></a>\s*$')
_HEADING = re.compile(r"^(#{1,6})\s+(.*)$")
_TABLE_RULE = re.compile(r"^\|?\s*:?-{3,}:?\s*(\|\s*:?-{3,}:?\s*)*\|?\s*$")
_BULLET = re.compile(r"^(\s*)[-*]\s+(.*)$")
_NUMBER = re.compile(r"^(\s*)\d+[.)]\s+(.*)$")


def inline(text: str) -> str:
    """Inline Markdown (code, links, images, bold, italics) to HTML; everything else escaped."""
    parts = re.split(r"(`[^`]*`)", text)
    out = []
    for part in parts:
        if part.startswith("`") and part.endswith("`") and len(part) >= 2:
            out.append(f"<code>{html.escape(part[1:-1])}</code>")
            continue
        part = html.escape(part, quote=False)
        part = re.sub(r"!\[([^\]]*)\]\(([^)]*)\)", r"\1", part)  # images: their text (the pages stand alone)
        part = re.sub(r"\[([^\]]+)\]\(([^)\s]+)\)", lambda m: f'<a href="{html.escape(m[2])}">{m[1]}</a>', part)
        part = re.sub(r"\*\*([^*]+)\*\*", r"<strong>\1</strong>", part)
        part = re.sub(r"(?<![\w*])\*([^*\s][^*]*)\*(?![\w*])", r"<em>\1</em>", part)
        out.append(part)
    return "".join(out)


def _cells(line: str) -> list[str]:
    line = line.strip()
    if line.startswith("|"):
        line = line[1:]
    if line.endswith("|") and not line.endswith("\\|"):
        line = line[:-1]
    cells, cell, code = [], "", False
    for ch in line:  # a | inside `code` is no cell border
        if ch == "`":
            code = not code
        if ch == "|" and not code:
            cells.append(cell.strip())
            cell = ""
        else:
            cell += ch
    cells.append(cell.strip())
    return cells


def table_html(lines: list[str]) -> str:
    head = "".join(f"<th>{inline(c)}</th>" for c in _cells(lines[0]))
    rows = "".join("<tr>" + "".join(f"<td>{inline(c)}</td>" for c in _cells(line)) + "</tr>" for line in lines[2:])
    return f"<table><thead><tr>{head}</tr></thead><tbody>{rows}</tbody></table>"


def to_html(markdown: str) -> str:
    """The README's Markdown subset to an HTML fragment."""
    lines = markdown.splitlines()
    out: list[str] = []
    para: list[str] = []
    i = 0

    def flush():
        if para:
            out.append(f"<p>{inline(' '.join(s.strip() for s in para))}</p>")
            para.clear()

    while i < len(lines):
        line = lines[i]
        if line.strip().startswith("```"):
            flush()
            code = []
            i += 1
            while i < len(lines) and not lines[i].strip().startswith("```"):
                code.append(lines[i])
                i += 1
            out.append(f"<pre><code>{html.escape(chr(10).join(code))}</code></pre>")
            i += 1
            continue
        if not line.strip():
            flush()
            i += 1
            continue
        if line.lstrip().startswith("<a id=") or line.lstrip().startswith("<!--"):
            flush()
            out.append(line.strip())
            i += 1
            continue
        m = _HEADING.match(line)
        if m:
            flush()
            level = len(m[1])
            out.append(f"<h{level}>{inline(m[2].strip())}</h{level}>")
            i += 1
            continue
        if line.lstrip().startswith("|") and i + 1 < len(lines) and _TABLE_RULE.match(lines[i + 1].strip()):
            flush()
            block = []
            while i < len(lines) and lines[i].lstrip().startswith("|"):
                block.append(lines[i])
                i += 1
            out.append(table_html(block))
            continue
        bullet, number = _BULLET.match(line), _NUMBER.match(line)
        if (bullet or number) and not para:
            tag = "ul" if bullet else "ol"
            pattern = _BULLET if bullet else _NUMBER
            items: list[str] = []
            while i < len(lines) and lines[i].strip():
                m = pattern.match(lines[i])
                if m and len(m[1]) <= 1:
                    items.append(m[2])
                elif items:
                    items[-1] += " " + lines[i].strip()  # a continued item (or a nested one, flattened)
                i += 1
            out.append(f"<{tag}>" + "".join(f"<li>{inline(item)}</li>" for item in items) + f"</{tag}>")
            continue
        para.append(line)
        i += 1
    flush()
    return "\n".join(out)


def sections(readme: str) -> dict[str, str]:
    """The README's section of each algorithm (by name) and of the model ("sar_optical_stereo"), as Markdown."""
    lines = readme.splitlines()
    found: dict[str, str] = {}
    for k, line in enumerate(lines):
        m = _ANCHOR.match(line)
        start = None
        if m:
            name, start = m[1], k + 1
        elif line.strip() == MODEL_HEADING:
            name, start = "sar_optical_stereo", k
        if start is None:
            continue
        while start < len(lines) and not lines[start].strip():
            start += 1
        level = len(_HEADING.match(lines[start])[1]) if _HEADING.match(lines[start]) else 3
        end = start + 1
        while end < len(lines):
            h = _HEADING.match(lines[end])
            if (h and len(h[1]) <= level) or _ANCHOR.match(lines[end]):
                break
            end += 1
        found[name] = "\n".join(lines[start:end]).strip()
    return found


def first_table(markdown: str) -> str:
    """The section's first pipe table as one line of HTML ("" where it has none)."""
    lines = markdown.splitlines()
    for k in range(len(lines) - 1):
        if lines[k].lstrip().startswith("|") and _TABLE_RULE.match(lines[k + 1].strip()):
            end = k
            while end < len(lines) and lines[end].lstrip().startswith("|"):
                end += 1
            return table_html(lines[k:end])
    return ""


MODEL_FILE = REPO / "processing_provider" / "models" / "sar_optical_stereo.model3"


def model_inputs(path: Path = MODEL_FILE) -> list[tuple[str, str]]:
    """(name, description) of the model's inputs, in the dialog's order (its parameterOrder), from the file."""
    from xml.etree import ElementTree

    root = ElementTree.parse(path).getroot()
    top = {opt.get("name"): opt for opt in root}  # the root is the model's map
    described = {}
    for definition in top["parameterDefinitions"]:
        fields = {opt.get("name"): opt.get("value") for opt in definition}
        if not fields.get("parameter_type", "").endswith("Destination"):
            described[definition.get("name")] = fields.get("description", "")
    order = [opt.get("value") for opt in top.get("parameterOrder", [])]
    names = [n for n in order if n in described] + sorted(n for n in described if n not in order)
    return [(n, described[n]) for n in names]


def page(name: str, markdown: str) -> str:
    title = html.escape(re.sub(r"[`#*]", "", markdown.splitlines()[0]).strip())
    body = to_html(markdown)
    if name == "sar_optical_stereo" and MODEL_FILE.is_file():
        rows = "".join(f"<tr><td><code>{html.escape(n)}</code></td><td>{html.escape(d)}</td></tr>"
                       for n, d in model_inputs())
        body += ("\n<h3>Inputs</h3><table><thead><tr><th>parameter</th><th>meaning (unit)</th></tr></thead>"
                 f"<tbody>{rows}</tbody></table>")
    return (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8"><title>{title}</title>'
            f"<style>{STYLE}</style></head><body>\n{body}\n"
            f'<p><small>From the plugin\'s README.md (sarstereo:{html.escape(name)}).</small></p>\n</body></html>\n')


def build(readme: Path = README, out: Path = OUT) -> list[Path]:
    """Write the pages; returns them."""
    found = sections(readme.read_text(encoding="utf-8"))
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for name, markdown in sorted(found.items()):
        target = out / f"{name}.html"
        target.write_text(page(name, markdown), encoding="utf-8")
        written.append(target)
        (out / f"{name}.table.html").write_text(first_table(markdown), encoding="utf-8")
    return written


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output", type=Path, default=OUT)
    args = parser.parse_args(argv)
    pages = build(out=args.output)
    print(f"wrote {len(pages)} help pages to {args.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
