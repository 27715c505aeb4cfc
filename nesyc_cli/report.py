"""One self-contained HTML page of a results folder: every table, plot, picture and rule diff in it.

Nothing is fetched when the page opens (no server, no CDN): pictures are inlined as base64, styles and
the one small script are in the page. The script marks `<body data-rendered=...>` with the tables and
pictures the browser actually drew, so a headless browser can check the page.
"""

from __future__ import annotations

import base64
import html
import io
import json
import re
from pathlib import Path

from nesyc_cli.errors import UsageError

# experiments in the paper's order; other tables follow by name
ORDER = ("table1", "table2", "rule_quality", "categories", "phases", "ablations", "scaling")
TOKEN_KEYS = ("prompt_tokens", "completion_tokens", "total_tokens", "cost_usd")
PICTURES = {".png": "image/png", ".gif": "image/gif", ".svg": "image/svg+xml"}

STYLE = """
body{font:14px/1.45 system-ui,sans-serif;margin:2em auto;max-width:1200px;color:#222;padding:0 1em}
h1{font-size:1.6em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:2em}
table{border-collapse:collapse;margin:.6em 0}td,th{border:1px solid #ccc;padding:.25em .6em;text-align:left}
th{background:#f3f3f3}img{max-width:100%;border:1px solid #eee;margin:.4em 0}
pre{background:#fafafa;border:1px solid #eee;padding:.6em;overflow-x:auto;font-size:12.5px}
.c{color:#888}.k{color:#a626a4;font-weight:600}.v{color:#986801}.p{color:#4078f2}.n{color:#50a14f}
.add{background:#e6ffed}.del{background:#ffeef0}.meta{color:#555}
"""

CHECK = """
window.addEventListener('load',function(){
 var imgs=document.images,ok=0,bad=0;
 for(var i=0;i<imgs.length;i++){if(imgs[i].complete&&imgs[i].naturalWidth>0){ok++}else{bad++}}
 document.body.dataset.rendered='tables='+document.querySelectorAll('table').length+
  ' images='+ok+' broken='+bad;
});
"""


def build(results: Path, renders: list[Path] | None = None) -> str:
    """The page for a results folder (and extra --render folders), as one HTML string."""
    if not results.is_dir():
        raise UsageError(f"{results}: no such results folder; run an experiment first (nesyc bench tasks)")
    parts = [f"<h1>nesyc results: {html.escape(results.name)}</h1>", _header(results)]
    for name in _tables(results):
        parts.append(_experiment(results, name))
    parts += _diffs(results)
    parts += _renders([results, *(renders or [])])
    if len(parts) == 2:
        parts.append("<p>No tables in this folder yet.</p>")
    body = "\n".join(parts)
    return (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        f"<title>nesyc report: {html.escape(results.name)}</title><style>{STYLE}</style></head>\n"
        f"<body>\n{body}\n<script>{CHECK}</script>\n</body></html>\n"
    )


def _header(results: Path) -> str:
    runs = _runs(results)
    if not runs:
        return "<p class=meta>No runs.jsonl here: commands, seeds and timings were not recorded.</p>"
    head = ("experiment", "command", "commit", "seed", "executor", "cells", "run", "kept", "CPU s", "wall s")
    rows = [
        (
            r.get("experiment"),
            r.get("command"),
            r.get("commit"),
            r.get("seed"),
            f"{r.get('executor')} ×{r.get('workers')}",
            r.get("cells"),
            r.get("computed"),
            r.get("skipped"),
            r.get("cpu_seconds"),
            r.get("wall_seconds"),
        )
        for r in runs
    ]
    tokens = _tokens(results)
    cost = (
        "Token costs: " + ", ".join(f"{k} {v:g}" for k, v in tokens.items())
        if tokens
        else "Token costs: none recorded (no model was called)."
    )
    return "<h2>Runs</h2>" + _html_table(head, rows) + f"<p class=meta>{html.escape(cost)}</p>"


def _runs(results: Path) -> list[dict]:
    path = results / "runs.jsonl"
    if not path.is_file():
        return []
    return [json.loads(line) for line in path.read_text(encoding="utf-8").splitlines() if line.strip()]


def _tokens(results: Path) -> dict[str, float]:
    totals: dict[str, float] = {}
    for path in sorted((results / "cells").rglob("*.json")):
        try:
            _add_tokens(json.loads(path.read_text(encoding="utf-8")).get("result"), totals)
        except ValueError:
            continue
    return totals


def _add_tokens(data, totals: dict[str, float]) -> None:
    if isinstance(data, dict):
        for key, value in data.items():
            if key in TOKEN_KEYS and isinstance(value, int | float):
                totals[key] = totals.get(key, 0) + value
            else:
                _add_tokens(value, totals)
    elif isinstance(data, list):
        for item in data:
            _add_tokens(item, totals)


def _tables(results: Path) -> list[str]:
    names = sorted(p.stem for p in results.glob("*.md"))
    return [n for n in ORDER if n in names] + [n for n in names if n not in ORDER]


def _experiment(results: Path, name: str) -> str:
    from markdown_it import MarkdownIt

    text = (results / f"{name}.md").read_text(encoding="utf-8")
    out = [f'<section id="{html.escape(name)}"><h2>{html.escape(name)}</h2>']
    out.append(MarkdownIt("commonmark", {"html": False}).enable("table").render(text))
    for suffix in (".svg", ".png"):
        picture = results / f"{name}{suffix}"
        if picture.is_file():
            out.append(_img(picture, f"{name} plot"))
    out.append("</section>")
    return "\n".join(out)


def _img(path: Path, alt: str, data: bytes | None = None, mime: str | None = None) -> str:
    data = data if data is not None else path.read_bytes()
    mime = mime or PICTURES[path.suffix.lower()]
    return f'<img alt="{html.escape(alt)}" src="data:{mime};base64,{base64.b64encode(data).decode()}">'


def _diffs(results: Path) -> list[str]:
    paths = sorted(p for p in results.rglob("*.diff") if "cells" not in p.parts)
    if not paths:
        return []
    out = ["<h2>Rule diffs</h2>"]
    for path in paths:
        name = path.relative_to(results).as_posix()
        out.append(f"<h3>{html.escape(name)}</h3><pre>{highlight(path.read_text(encoding='utf-8'))}</pre>")
    return out


TOKEN = re.compile(
    r"(?P<c>%.*$)|(?P<k>:-|\bnot\b)|(?P<p>\b(?:holds|action)\b)|(?P<v>\b[A-Z][A-Za-z0-9_]*\b)|(?P<n>\b\d+\b)",
    re.MULTILINE,
)


def highlight(text: str) -> str:
    """Rule text or a rule diff as HTML: comments, keywords, variables; added and removed lines."""
    lines = []
    for line in text.splitlines():
        spans, last = [], 0
        for match in TOKEN.finditer(line):
            spans.append(html.escape(line[last : match.start()]))
            spans.append(f'<span class="{match.lastgroup}">{html.escape(match.group())}</span>')
            last = match.end()
        spans.append(html.escape(line[last:]))
        kind = {"+": "add", "-": "del"}.get(line[:1])
        lines.append(f'<span class="{kind}">{"".join(spans)}</span>' if kind else "".join(spans))
    return "\n".join(lines)


def _renders(folders: list[Path]) -> list[str]:
    """Contact sheets and GIFs under the folders; an episode folder of step PNGs without a GIF gets one."""
    out = []
    for folder in folders:
        if not folder.is_dir():
            raise UsageError(f"{folder}: no such --render folder")
        for sheet in sorted(folder.rglob("contact_sheet.png")):
            name = sheet.parent.relative_to(folder).as_posix()
            gifs = sorted(sheet.parent.glob("*.gif"))
            frames = sorted(sheet.parent.glob("step_*.png"))
            out.append(f"<h3>{html.escape(name)}</h3>" + _img(sheet, f"contact sheet of {name}"))
            if gifs:
                out += [_img(g, f"animation of {name}") for g in gifs]
            elif frames:
                out.append(_img(sheet, f"animation of {name}", _gif(frames), "image/gif"))
    return (["<h2>Renders</h2>"] + out) if out else []


def _gif(frames: list[Path]) -> bytes:
    from PIL import Image

    images = [Image.open(f).convert("P", palette=Image.Palette.ADAPTIVE) for f in frames]
    buffer = io.BytesIO()
    images[0].save(buffer, format="GIF", save_all=True, append_images=images[1:], duration=600, loop=0)
    return buffer.getvalue()


def _html_table(head, rows) -> str:
    cells = "".join(f"<th>{html.escape(str(h))}</th>" for h in head)
    body = "".join(
        "<tr>" + "".join(f"<td>{html.escape('' if v is None else str(v))}</td>" for v in row) + "</tr>"
        for row in rows
    )
    return f"<table><thead><tr>{cells}</tr></thead><tbody>{body}</tbody></table>"
