"""The report page: one HTML file, figures as PNG files beside it (relative links), no scripts or
external resources. Missing or failed runs appear as rows marked `gap` (class "gap") with the
reason; figures whose data are missing appear as marked gaps with the reason."""

import html
import math
import os

CSS = """
body{font-family:sans-serif;max-width:1400px;margin:1em auto;padding:0 1em;color:#222}
h1{font-size:1.6em} h2{border-bottom:1px solid #ccc;margin-top:2em} h3{margin-top:1.4em}
table{border-collapse:collapse;margin:0.6em 0;font-size:0.86em}
th,td{border:1px solid #bbb;padding:2px 6px;text-align:right}
th{background:#eee} td.l,th.l{text-align:left}
tr.gap td{background:#fde2e2;color:#900} span.gap{background:#fde2e2;color:#900;padding:0 4px}
.warn{color:#a60} .ok{color:#060} figure{margin:1em 0} figcaption{font-size:0.85em;color:#444;max-width:1100px}
img{max-width:100%;border:1px solid #ddd} code{background:#f4f4f4;padding:0 3px}
div.gapfig{border:2px dashed #c66;padding:1em;color:#900;background:#fff5f5;margin:1em 0}
p.note{font-size:0.88em;color:#444;max-width:1100px}
"""


def esc(x):
    return html.escape(str(x), quote=True)


def num(x, scale=1.0, digits=3, pct=False):
    """A number for a table cell ('-' for None/NaN); pct: x as a percentage."""
    if x is None:
        return "&ndash;"
    try:
        v = float(x) * (100.0 if pct else scale)
    except (TypeError, ValueError):
        return esc(x)
    if not math.isfinite(v):
        return "&ndash;"
    if pct:
        return f"{v:+.1f} %"
    if v != 0 and (abs(v) >= 1e5 or abs(v) < 10 ** -(digits)):
        return f"{v:.{digits}g}"
    return f"{v:.{digits}f}"


def gap_text(reason):
    return f'<span class="gap">gap: {esc(reason)}</span>'


def table(headers, rows, table_id=None, left_cols=1, row_classes=None):
    """rows: lists of cell HTML (already escaped/formatted)."""
    tid = f' id="{esc(table_id)}"' if table_id else ""
    out = [f"<table{tid}><thead><tr>"]
    out += [f'<th class="{"l" if i < left_cols else ""}">{h}</th>' for i, h in enumerate(headers)]
    out.append("</tr></thead><tbody>")
    for k, r in enumerate(rows):
        cls = (row_classes or {}).get(k)
        out.append(f'<tr class="{cls}">' if cls else "<tr>")
        out += [f'<td class="{"l" if i < left_cols else ""}">{c}</td>' for i, c in enumerate(r)]
        out.append("</tr>")
    out.append("</tbody></table>")
    return "".join(out)


def figure(fig, report_dir):
    if fig.gap:
        return (f'<div class="gapfig" id="fig-{esc(fig.key)}"><b>Figure missing (gap):</b> '
                f'{esc(fig.reason)}<br><small>{esc(fig.caption)}</small></div>')
    rel = os.path.relpath(fig.path, report_dir)
    return (f'<figure id="fig-{esc(fig.key)}"><img src="{esc(rel)}" alt="{esc(fig.key)}">'
            f"<figcaption>{esc(fig.caption)}</figcaption></figure>")


def image(path, report_dir, caption, key):
    rel = os.path.relpath(path, report_dir)
    return (f'<figure id="fig-{esc(key)}"><img src="{esc(rel)}" alt="{esc(key)}">'
            f"<figcaption>{esc(caption)}</figcaption></figure>")


def page(title, body_parts):
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<title>{esc(title)}</title><style>{CSS}</style></head><body>\n"
            + "\n".join(body_parts) + "\n</body></html>\n")
