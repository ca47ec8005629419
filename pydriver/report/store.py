"""The versioned run stores' CSV files (docs/data): one row per run, typed on reading, written atomically and
sorted by the run's point so that the same runs give the same bytes. Shared by the simple-shear store
(pydriver.report.kstar_map) and the plane-shear store (pydriver.report.plane_shear_store)."""

from __future__ import annotations

import csv
import math
import os
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pydriver.atomic import write_atomic

#: the columns every store ends with: where a row came from (scene identity, sweep case, units, commit, UTC
#: day, source folder or document)
PROVENANCE: dict[str, type] = {
    "identity": str,
    "case_id": str,
    "units": str,
    "commit": str,
    "date": str,
    "source": str,
}


def cell(value: Any) -> str:
    """A value as the store writes it: empty for None or a non-finite float, 8 significant digits."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return "" if not math.isfinite(value) else format(value, ".8g")
    return str(value)


def case_source(case: Path, record: Mapping[str, Any]) -> str:
    """A row's `source`: `sweep/case` of the folder where the run ran, a copy's original (`reused_from`, set
    where a sweep reused another's case), so that the run and its copy make one row, not a replaced one."""
    ran = Path(record["reused_from"]) if record.get("reused_from") else case
    return ran.parent.parent.name + "/" + ran.name


def case_dirs(folder: Path) -> list[Path]:
    """The finished case folders under a sweep output folder (or the folder itself, if it is one)."""
    if (folder / "result.json").is_file():
        return [folder]
    return sorted(p.parent for p in folder.glob("cases/*/result.json"))


@dataclass(frozen=True)
class Layout:
    """A store's columns in order, each with its type (float, int, bool or str), and the columns of a run's
    point (its sort key)."""

    columns: Mapping[str, type]
    key: Sequence[str]

    def parse(self, name: str, text: str) -> Any:
        if text == "":
            return None
        kind = self.columns[name]
        if kind is bool:
            return text == "true"
        return kind(text)

    def read(self, path: str | os.PathLike) -> list[dict[str, Any]]:
        """The stored rows (an absent file: none)."""
        path = Path(path)
        if not path.exists():
            return []
        with path.open(newline="") as handle:
            return [{k: self.parse(k, row.get(k, "")) for k in self.columns} for row in csv.DictReader(handle)]

    def order(self, row: Mapping[str, Any]) -> tuple:
        return tuple(row[k] for k in self.key) + (row.get("date") or "", row.get("identity") or "")

    def write(self, path: str | os.PathLike, rows: Iterable[Mapping[str, Any]]) -> None:
        """Write the store atomically, sorted by point."""
        ordered = sorted(rows, key=self.order)

        def write(handle: Any) -> None:
            writer = csv.writer(handle, lineterminator="\n")
            writer.writerow(list(self.columns))
            writer.writerows([cell(r.get(k)) for k in self.columns] for r in ordered)

        Path(path).parent.mkdir(parents=True, exist_ok=True)
        write_atomic(path, write)

    def same(self, a: Mapping[str, Any], b: Mapping[str, Any]) -> bool:
        """Whether two rows would be written alike."""
        return all(cell(a.get(k)) == cell(b.get(k)) for k in self.columns)

    def point(self, row: Mapping[str, Any]) -> tuple:
        """The run's point: its key columns, numbers compared as floats."""
        return tuple(float(row[k]) if self.columns[k] in (float, int) else str(row[k]) for k in self.key)

    def merge(
        self, stored: Sequence[Mapping[str, Any]], new: Sequence[Mapping[str, Any]]
    ) -> tuple[list[dict[str, Any]], dict[str, int], set[int]]:
        """The store with the new rows merged in: a new row replaces the stored row of the same scene identity,
        else the stored row of the same point that has no identity or the same; otherwise it is added. A row
        written alike changes nothing, so collecting the same folders twice is a no-op. Returns (rows, counts,
        the indices of the rows that came new)."""
        rows = [dict(r) for r in stored]
        fresh: set[int] = set()
        counts = {"added": 0, "replaced": 0, "unchanged": 0}
        for n in new:
            ident = n.get("identity")
            at = next((i for i, r in enumerate(rows) if ident and r.get("identity") == ident), None)
            if at is None:
                at = next(
                    (
                        i
                        for i, r in enumerate(rows)
                        if self.point(r) == self.point(n) and (not r.get("identity") or r.get("identity") == ident)
                    ),
                    None,
                )
            if at is None:
                rows.append(dict(n))
                fresh.add(len(rows) - 1)
                counts["added"] += 1
            elif self.same(rows[at], n):
                counts["unchanged"] += 1
            else:
                rows[at] = dict(n)
                fresh.add(at)
                counts["replaced"] += 1
        return rows, counts, fresh
