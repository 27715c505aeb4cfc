"""The experiments' PNG charts and markdown tables, drawn one way. matplotlib is imported only when a
chart is drawn, so listing or running a bench without `--results` stays cheap."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any


def pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")  # no display on CI machines; a file is all we draw
    import matplotlib.pyplot as plt

    return plt


def save_figure(fig: Any, path: Path) -> None:
    """Write the PNG without matplotlib's version in it, so the same rows give the same bytes."""
    fig.savefig(path, dpi=110, metadata={"Software": None})
    pyplot().close(fig)


def grouped_bars(
    ax: Any,
    groups: Sequence[str],
    series: Mapping[str, Sequence[float]],
    errors: Mapping[str, Sequence[float]] | None = None,
    fontsize: float | None = None,
) -> None:
    """One cluster of bars per group, one bar per series inside it."""
    width = 0.8 / max(len(series), 1)
    for i, (name, values) in enumerate(series.items()):
        ax.bar(
            [x + i * width for x in range(len(groups))],
            values,
            width,
            yerr=(errors or {}).get(name),
            label=name,
            capsize=3,
        )
    ax.set_xticks([x + width * (len(series) - 1) / 2 for x in range(len(groups))], groups, fontsize=fontsize)


def sr_panels(panels: dict[str, list[dict]], group_key: str, path: Path) -> None:
    """One panel per title: each method's SR (mean ± std over seeds) per value of `group_key`."""
    plt = pyplot()
    fig, axes = plt.subplots(1, len(panels), figsize=(5 * len(panels), 3.6), squeeze=False)
    for ax, (title, rows) in zip(axes[0], panels.items(), strict=True):
        groups = list(dict.fromkeys(r[group_key] for r in rows))
        methods = list(dict.fromkeys(r["method"] for r in rows))
        found = {m: [_find(rows, {group_key: g, "method": m}) for g in groups] for m in methods}
        grouped_bars(
            ax,
            groups,
            {m: [r["sr"]["mean"] if r else 0 for r in cells] for m, cells in found.items()},
            {m: [r["sr"]["std"] if r else 0 for r in cells] for m, cells in found.items()},
        )
        ax.set_ylim(0, 100)
        ax.set_title(title)
        ax.set_ylabel("SR (%)")
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper center", ncol=len(labels), frameon=False)
    fig.tight_layout(rect=(0, 0, 1, 0.9))
    save_figure(fig, path)


def bar_chart(path: Path, labels: list[str], series: dict[str, list[float]], ylabel: str) -> None:
    """One panel of labelled clusters, the legend above it."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(max(5.0, 0.9 * len(labels) + 2), 3.8))
    grouped_bars(ax, labels, series, fontsize=7)
    ax.set_ylim(0, 105)
    ax.set_ylabel(ylabel)
    ax.legend(frameon=False, ncol=len(series), loc="upper center", bbox_to_anchor=(0.5, 1.15))
    fig.tight_layout()
    save_figure(fig, path)


def markdown_table(header: Sequence[str], rows: Iterable[Sequence[object]]) -> list[str]:
    """A markdown table's lines; cells are written with str()."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(cell) for cell in row) + " |" for row in rows]
    return lines


def mean_std(row: dict | None, key: str) -> str:
    """A `{mean, std}` metric of a result row as `m ± s`, or `-` where the cell was not run."""
    return f"{row[key]['mean']:.1f} ± {row[key]['std']:.1f}" if row else "-"


def method_grid(
    rows: list[dict], columns: Sequence[Any], cell: Callable[[list[dict], Any], list[str]]
) -> list[list[str]]:
    """One line per method (in first-seen order): its name, then `cell(method_rows, column)` per column."""
    out = []
    for method in dict.fromkeys(r["method"] for r in rows):
        mine = [r for r in rows if r["method"] == method]
        out.append([method] + [text for column in columns for text in cell(mine, column)])
    return out


def _find(rows: list[dict], match: dict) -> dict | None:
    return next((r for r in rows if all(r[k] == v for k, v in match.items())), None)
