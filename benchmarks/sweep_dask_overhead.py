"""What running a sweep's cases on dask costs per case, against the local process pool, measured in one run.

Scene: the theory backend's simple shear (the closures' root, ~ms of work per case), so the wall time is
almost all machinery: the per-case cost of each way of running is what it adds to every real case.
Both use 2 worker processes (a LocalCluster with 2 workers of 1 thread, and ProcessPoolExecutor(2));
the cluster's start-up is timed apart (a real cluster is started once, for many sweeps). Each way runs
a warm-up sweep first (imports in the worker processes), then `--repeats` fresh sweeps of `--cases` cases.
Run:  .venv/bin/python benchmarks/sweep_dask_overhead.py [--cases 96] [--repeats 3]
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from pydriver.study.sweeps import run_sweep, sweep_from_dict  # noqa: E402


def grid(cases: int):
    phis = [round(0.05 + 0.5 * i / max(1, cases // 2 - 1), 6) for i in range(cases // 2)]
    return sweep_from_dict(
        {"scene": "simple-shear", "model": ["kt", "ekt"], "backend": "theory", "parameters": {"e": 0.9, "phi": phis}}
    )


def best_of(repeats: int, run) -> float:
    times = []
    for _ in range(repeats):
        folder = Path(tempfile.mkdtemp(prefix="sweep-bench-"))
        try:
            start = time.perf_counter()
            run(folder)
            times.append(time.perf_counter() - start)
        finally:
            shutil.rmtree(folder, ignore_errors=True)
    return min(times)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--cases", type=int, default=96)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args(argv)
    from distributed import LocalCluster

    sweep = grid(args.cases)
    n = len(sweep.cases())
    serial = best_of(args.repeats, lambda out: run_sweep(sweep, out, workers=1, progress=False))
    pool = lambda out: run_sweep(sweep, out, workers=2, progress=False)  # noqa: E731
    best_of(1, pool)  # warm-up
    t_pool = best_of(args.repeats, pool)
    start = time.perf_counter()
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        t_start = time.perf_counter() - start
        on_dask = lambda out: run_sweep(sweep, out, scheduler=cluster.scheduler_address, progress=False)  # noqa: E731
        best_of(1, on_dask)  # warm-up: the workers import pydriver and scipy once
        t_dask = best_of(args.repeats, on_dask)
    print(f"{n} theory cases, best of {args.repeats}; 2 worker processes each way")
    print(f"  serial (workers=1)          {serial:8.3f} s  {1e3 * serial / n:8.2f} ms/case")
    print(f"  local pool (workers=2)      {t_pool:8.3f} s  {1e3 * t_pool / n:8.2f} ms/case")
    print(
        f"  dask LocalCluster (2x1)     {t_dask:8.3f} s  {1e3 * t_dask / n:8.2f} ms/case "
        f"(cluster start {t_start:.2f} s, not included)"
    )
    print(f"  dask / local pool           {t_dask / t_pool:8.2f}")
    print(f"  dask overhead per case      {1e3 * (t_dask - t_pool) / n:8.2f} ms over the pool")
    return 0


if __name__ == "__main__":
    sys.exit(main())
