"""The stability matrix as a Markdown table (outcome counts first): for the report and `pydriver stability`."""

from __future__ import annotations

from typing import Any


def summary_markdown(rows: list[dict[str, Any]]) -> str:
    counts: dict[str, int] = {}
    for r in rows:
        counts[r["outcome"]] = counts.get(r["outcome"], 0) + 1
    lines = [
        "Outcomes: " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())),
        "",
        "| case | scene | model | parameters | outcome | evidence | independent answer | rel. diff | wall s |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['label']} | {r['scene']} | {r['model']} | {r['params']} | {r['outcome']} | "
            f"{r['evidence'].replace('|', '/')} | {r['theory'].replace('|', '/')} | "
            f"{r['difference_to_theory']} | {r['wall_s']} |"
        )
    return "\n".join(lines)
