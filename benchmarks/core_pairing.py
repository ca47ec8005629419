"""Do this machine's cores run side by side at full speed? The ceiling for any two-thread speed-up.

The DEM's two-thread step (docs/dem.md, "The DEM on two cores") burns more CPU time per particle-step
than the one-thread step for the same work. Part of that can be the machine rather than the kernel: two
virtual CPUs that the hypervisor places on one physical core's two hardware threads (SMT), or on a host
that is oversubscribed, share their execution units, so each runs slower while the other is busy.

This benchmark measures it without the DEM: the same loop, in one process alone and then in two
processes at once (one per core, started together), for

- `compute`: eight dependent multiply-add chains in registers (latency-bound, no memory traffic): slows
  only if the two virtual CPUs time-share a core or the clock drops when both run;
- `l1`, `l2`, `l3`: a vectorised read-modify-write sweep over 16 KB, 1 MB and 8 MB (the DEM's hot arrays
  at N = 2e4 are about 4 MB): throughput-bound on the load/store and FP units and the caches, which SMT
  siblings share (l1, l2) and every core shares (l3, memory).

and prints each pair's rate over the lone rate. Independent cores give 1.0 for compute, l1 and l2; SMT
siblings or a time-shared core about 0.5-0.7. Best of --repeat runs, alternating; measure on an idle
machine and say its load.

    .venv/bin/python benchmarks/core_pairing.py [--repeat 5] [--seconds 1.0] [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import os
import time
from typing import Any

import numpy as np


def _kernels():  # compiled in each process (numba caches it on disk)
    import numba

    @numba.njit(cache=True)
    def compute(n: int) -> float:
        # eight independent multiply-add chains: throughput-bound on the FP units, nothing from memory
        # started off their fixed points (1.0), so no iteration is invariant and the compiler cannot fold it
        a0, a1, a2, a3, a4, a5, a6, a7 = 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8
        for _ in range(n):
            a0 = a0 * 0.9999999 + 1e-7
            a1 = a1 * 0.9999998 + 2e-7
            a2 = a2 * 0.9999997 + 3e-7
            a3 = a3 * 0.9999996 + 4e-7
            a4 = a4 * 0.9999995 + 5e-7
            a5 = a5 * 0.9999994 + 6e-7
            a6 = a6 * 0.9999993 + 7e-7
            a7 = a7 * 0.9999992 + 8e-7
        return a0 + a1 + a2 + a3 + a4 + a5 + a6 + a7

    @numba.njit(cache=True)
    def sweep(x: np.ndarray, sweeps: int) -> float:
        for _ in range(sweeps):
            for i in range(x.size):
                x[i] = x[i] * 0.999 + 1e-3
        return x[0]

    return compute, sweep


COMPUTE_STEP = 5_000_000  # loop trips per call
SWEEP_BYTES = {"l1": 16 * 1024, "l2": 1024 * 1024, "l3": 8 * 1024 * 1024}
SWEEP_TRAFFIC = 256 * 1024 * 1024  # bytes swept per call, whatever the size
KINDS = ("compute", *SWEEP_BYTES)


def _rate(kind: str, seconds: float) -> float:
    """Work units per second of one process running `kind` for about `seconds`."""
    os.environ.setdefault("NUMBA_NUM_THREADS", "1")
    compute, sweep = _kernels()
    x = np.ones(SWEEP_BYTES.get(kind, 8) // 8)
    sweeps = SWEEP_TRAFFIC // x.nbytes
    call = (lambda: compute(COMPUTE_STEP)) if kind == "compute" else (lambda: sweep(x, sweeps))
    call()  # compiled and warm
    done, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        call()
        done += 1
    return done / (time.perf_counter() - t0)


def _worker(kind: str, seconds: float, start: Any, out: Any) -> None:
    _kernels()[0](10)  # compile (or load the cache) before the common start
    start.wait()
    out.put(_rate(kind, seconds))


def _run(kind: str, processes: int, seconds: float) -> list[float]:
    ctx = mp.get_context("spawn")  # fresh processes, no numba state inherited
    start, out = ctx.Event(), ctx.Queue()
    procs = [ctx.Process(target=_worker, args=(kind, seconds, start, out)) for _ in range(processes)]
    for p in procs:
        p.start()
    time.sleep(2.0)  # let both import and compile before they start together
    start.set()
    rates = [out.get() for _ in procs]
    for p in procs:
        p.join()
    return rates


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--seconds", type=float, default=1.0)
    ap.add_argument("--json", default=None, help="write the rows here")
    args = ap.parse_args()
    rows = []
    print(f"load at start: {os.getloadavg()[0]:.2f} (1 min), cores {os.cpu_count()}")
    for kind in KINDS:
        alone, pair = [], []
        for _ in range(args.repeat):  # alternating, best of repeat
            alone.append(_run(kind, 1, args.seconds)[0])
            pair.append(min(_run(kind, 2, args.seconds)))  # the slower of the two, per run
        best_alone, best_pair = max(alone), max(pair)
        rows.append({"kind": kind, "alone": best_alone, "pair_each": best_pair, "ratio": best_pair / best_alone})
        print(
            f"{kind:8s} one process {best_alone:8.2f}/s   each of two at once {best_pair:8.2f}/s   "
            f"ratio {best_pair / best_alone:.2f} (1.0: independent cores)"
        )
    print(f"load at end: {os.getloadavg()[0]:.2f}")
    if args.json:
        with open(args.json, "w") as handle:
            json.dump(rows, handle, indent=1)


if __name__ == "__main__":
    main()
