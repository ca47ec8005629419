"""Golden outputs: a fixed set of representative runs, recorded before a refactor and checked after it.

Not a correctness test (tests/ compare against independent answers); a guard that moving code changed no
number. Every run names all its physical parameters explicitly, so a changed default does not move it.
The continuum must agree to 1e-12 relative; the DEM bit for bit (the same seed and thread count: its
trajectories are ISA-independent, docs/working-here.md, but not thread-count-independent).

    python3 benchmarks/golden_outputs.py --record benchmarks/golden.json   # before
    python3 benchmarks/golden_outputs.py --check benchmarks/golden.json    # after: exit 1 on any difference

The runs go through the command line (`pydriver ... --json`), the interface users have; a command line
that the refactor changes gets its new spelling in RUNS, never other physics.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import math
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
PY = str(REPO / ".venv" / "bin" / "python") if (REPO / ".venv" / "bin" / "python").exists() else sys.executable
REL = 1e-12

THEORY = ["--phi", "0.5", "--e", "0.9", "--kstar", "1e5"]
FOAM_SIMPLE = ["phi=0.49", "e=0.9", "kstar=1e5", "d=0.008", "rho=2700", "gammadot=1"]
FOAM_PLANE = [
    "e=0.9",
    "kstar=2e5",
    "d=0.008",
    "rho=2700",
    "U=0.2",
    "H=0.2",
    "cells=40",
    "phi_mean=0.456",
    "specularity=0.1",
]
DEM_SIMPLE = [
    "phi=0.5",
    "e=0.9",
    "kstar=1e5",
    "d=1",
    "rho=1",
    "gammadot=1",
    "T0=1",
    "particles=500",
    "strain=3",
    "samples=10",
    "seed=7",
]
DEM_PLANE = [
    "e=0.9",
    "kstar=1e4",
    "d=0.008",
    "rho=2700",
    "U=0.2",
    "L=0.08",
    "H=0.08",
    "W=0.048",
    "particles=500",
    "wall_count=120",
    "elastic_time=0.02",
    "steps=2000",
    "samples=10",
    "slices=5",
    "seed=3",
]
DEM_COOL = [
    "phi=0.1",
    "e=0.8",
    "d=1",
    "rho=1.909859317102744",
    "particles=300",
    "T0=1",
    "tc_tE0=0.01",
    "time_tE=5",
    "samples=10",
    "seed=2",
    "gas=none",
]  # reduced units (d = 1, rho = 6/pi): recorded without an air check

RUNS: dict[str, list[str]] = {
    **{
        f"theory-simple-shear-{m}": ["theory", "simple-shear", *THEORY, "--model", m, "--json"]
        for m in ("kt", "mkt", "ekt")
    },
    **{
        f"openfoam-simple-shear-{m}": ["run", "simple-shear", "--model", m, "--set", *FOAM_SIMPLE, "--json"]
        for m in ("kt", "mkt", "ekt")
    },
    **{
        f"openfoam-plane-shear-{m}": ["run", "plane-shear", "--model", m, "--set", *FOAM_PLANE, "--json"]
        for m in ("kt", "mkt", "ekt")
    },
    "dem-simple-shear-1thread": ["dem", "simple-shear", "--set", *DEM_SIMPLE, "threads=1", "--json", "--quiet"],
    "dem-simple-shear-2threads": ["dem", "simple-shear", "--set", *DEM_SIMPLE, "threads=2", "--json", "--quiet"],
    "dem-simple-shear-friction": [
        "dem",
        "simple-shear",
        "--set",
        *DEM_SIMPLE,
        "mu=0.3",
        "threads=1",
        "--json",
        "--quiet",
    ],
    "dem-plane-shear": ["dem", "plane-shear", "--set", *DEM_PLANE, "threads=1", "--json", "--quiet"],
    "dem-cooling": ["dem", "cooling", "--set", *DEM_COOL, "threads=1", "--json", "--quiet"],
}
# run-dependent entries: paths, times, rates, versions
VOLATILE = (
    "out",
    "case",
    "wall",
    "time_s",
    "_s",
    "rate",
    "per_s",
    "version",
    "log",
    "date",
    "host",
    "elapsed",
    "seconds",
    "resumed",
    "file",
    "vtk",
    "dir",
    "path",
    "message",
)


def _volatile(key: str) -> bool:
    k = key.lower()
    return any(k == v or k.endswith(v) or v in k.split("_") for v in VOLATILE)


def _numbers(obj, prefix: str = "") -> dict[str, object]:
    """Flatten a JSON answer into key -> number (or string) for the physical entries."""
    out: dict[str, object] = {}
    if isinstance(obj, dict):
        for k, v in obj.items():
            if not _volatile(str(k)):
                out.update(_numbers(v, f"{prefix}{k}."))
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            out.update(_numbers(v, f"{prefix}{i}."))
    elif isinstance(obj, (int, float, str)) or obj is None:
        out[prefix.rstrip(".")] = obj
    return out


def _series_before_slip(text: str) -> str:
    """The time series as recorded before plane shear's last column `slip` (2026-12-24) was added: the
    digests stay those of the trajectory."""
    lines = text.splitlines(keepends=True)
    if not lines or not lines[0].rstrip("\n").endswith(",slip"):
        return text
    return "".join(line[: line.rindex(",")] + "\n" for line in lines)


def _dem_digest(out: Path) -> str:
    """sha256 of the run's time series and final state (positions, velocities): bit-identity of the run."""
    import numpy as np

    h = hashlib.sha256(_series_before_slip((out / "timeseries.csv").read_text()).encode())
    ck = out / "checkpoint.npz"
    if ck.exists():
        with np.load(ck) as c:
            order = np.argsort(c["sys_ids"])
            for name in ("sys_pos", "sys_vel"):
                h.update(np.ascontiguousarray(c[name][order]).tobytes())
    return h.hexdigest()


def run_one(name: str, argv: list[str], work: Path) -> dict[str, object]:
    argv = list(argv)
    out = work / name
    if argv[0] == "dem":
        argv += ["--out", str(out)]
    elif argv[0] == "run":
        argv += ["--case", str(out)]
    t0 = time.perf_counter()
    proc = subprocess.run([PY, "-m", "pydriver", *argv], cwd=REPO, capture_output=True, text=True)
    if proc.returncode != 0:
        raise SystemExit(f"golden: {name} failed (exit {proc.returncode}): {proc.stderr.strip()[-400:]}")
    values = {
        k: v
        for k, v in _numbers(json.loads(proc.stdout)).items()
        if not (isinstance(v, str) and v.startswith(str(work)))
    }  # paths into this run's folder
    prof = out / "profiles.csv"
    if prof.exists():  # the profiles' numbers, not their path
        lines = prof.read_text().split("\n")
        head = [ln for ln in lines if ln and not ln.startswith("#")]
        cols = head[0].split(",")
        for row_no, row in enumerate(head[1:]):
            for c, v in zip(cols, row.split(",")):
                values[f"profiles.csv.{c}.{row_no}"] = float(v)
    rec: dict[str, object] = {"argv": argv[:-2] if argv[0] in ("dem", "run") else argv, "values": values}
    if argv[0] == "dem":
        rec["digest"] = _dem_digest(out)
    print(f"golden: {name} ({time.perf_counter() - t0:.1f} s)", file=sys.stderr)
    return rec


def _differs(a: object, b: object) -> bool:
    if isinstance(a, float) and isinstance(b, (int, float)):
        if math.isnan(a) or math.isnan(float(b)):
            return not (math.isnan(a) and math.isnan(float(b)))
        return abs(a - float(b)) > REL * max(abs(a), abs(float(b)), 1e-300)
    return a != b


def compare(old: dict, new: dict) -> list[str]:
    bad = []
    for name, rec in old.items():
        got = new.get(name)
        if got is None:
            bad.append(f"{name}: not run")
            continue
        if "digest" in rec and rec["digest"] != got.get("digest"):
            bad.append(f"{name}: the DEM trajectory is not bit-identical")
        for key, v in rec["values"].items():
            if key not in got["values"]:
                bad.append(f"{name}: {key} missing")
            elif _differs(v, got["values"][key]):
                bad.append(f"{name}: {key} = {got['values'][key]!r}, was {v!r}")
    return bad


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--record", metavar="FILE")
    g.add_argument("--check", metavar="FILE")
    ap.add_argument("--only", help="comma-separated run names")
    a = ap.parse_args()
    names = a.only.split(",") if a.only else list(RUNS)
    with tempfile.TemporaryDirectory(prefix="golden_") as tmp:
        new = {n: run_one(n, RUNS[n], Path(tmp)) for n in names}
    if a.record:
        Path(a.record).write_text(json.dumps(new, indent=1, sort_keys=True) + "\n")
        print(f"golden: {len(new)} runs recorded in {a.record}")
        return 0
    old = json.loads(Path(a.check).read_text())
    old = {n: r for n, r in old.items() if n in names}
    bad = compare(old, new)
    for line in bad:
        print(line)
    print(f"golden: {len(old) - len({b.split(':')[0] for b in bad})} of {len(old)} runs unchanged")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
