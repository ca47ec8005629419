"""Throughput of the bundled DEM against LAMMPS gran/hooke, in one command.

Scene: Lees-Edwards simple shear, phi = 0.5, e = 0.9, k* = 2e5, dt = t_DEM/50; skin: dem's default, LAMMPS 0.1 d.
Each N: one dem run melts the lattice start (warm strain 0.3; this also compiles or loads the kernels),
and that sheared state is the start of every measurement, dem's (restored from its state) and LAMMPS's
(exported). The two codes alternate, `--repeat` times each (threads against MPI ranks); the table shows
the best and the median particle-steps/s of each and the ratio of the bests. dem's rate is wall time
over the timed steps (rebuilds included); LAMMPS's is its Loop time.

Also printed: the cost per particle-step against N (the flatness goal), the bytes one step streams per
particle (the arrays the fused one-thread sweep reads and writes; list entries counted as measured) and
the rate that memory bandwidth alone would allow, from a copy over an array larger than the caches
measured in the same run. The load average is printed beside each row: on a shared machine the
absolute numbers are unreliable, the ratios less so.

    .venv/bin/python benchmarks/dem_throughput.py            # N = 2e3, 2e4, 2e5; 1 and 2 threads; best of 3
    .venv/bin/python benchmarks/dem_throughput.py --quick    # N = 2e3, 2e4; about 3 minutes idle
    options: --sizes N.. --threads T.. --repeat R --particle-steps P --skin S --lammps-skin S --no-lammps
             --json FILE (the rows: N, threads, dem_best, dem_median, lammps_best, lammps_median, ...)
             --spin (idle threads and ranks busy-wait, for an idle machine; default: they sleep / yield)
LAMMPS (Debian: apt-get install -y lammps) is skipped with a message when `lmp` is absent.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

# waiting policy of both codes' idle threads/ranks, fixed before numba starts its threads: by default they
# sleep or yield (fair on a shared machine); --spin: both busy-wait (an idle machine, small N)
if "--spin" in sys.argv:
    os.environ["OMP_WAIT_POLICY"] = "ACTIVE"
    os.environ["OMPI_MCA_mpi_yield_when_idle"] = "0"
else:
    os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
    os.environ.setdefault("OMPI_MCA_mpi_yield_when_idle", "1")

import numba  # noqa: E402
import numpy as np  # noqa: E402

from dem.scenes import SimpleShear, build  # noqa: E402


def loadavg() -> str:
    try:
        return Path("/proc/loadavg").read_text().split()[0]  # 1-minute
    except OSError:
        return "?"


def start_state(n: int, skin: float, warm_strain: float = 0.3):
    """A system of n particles sheared from its lattice start by warm_strain, and its state."""
    numba.set_num_threads(1)
    p = SimpleShear(phi=0.5, e=0.9, kstar=2e5, particles=n, strain=1.0, skin=skin, threads=1)
    s = build(p).system
    s.run(max(1, int(warm_strain / (p.gammadot * s.dt))))
    return s, {k: np.copy(v) for k, v in s.state_dict().items()}


def measure_dem(s, state: dict, threads: int, steps: int) -> tuple[float, float, float]:
    """(particle-steps/s, rebuilds per step, list entries per particle) of `steps` steps from `state`."""
    numba.set_num_threads(threads)
    s.load_state({k: np.copy(v) for k, v in state.items()})
    s.run(1)  # buffers for this thread count (and any first call) outside the timing
    b0, ps0 = s.n_builds, s.pair_steps
    t0 = time.perf_counter()
    s.run(steps)
    wall = time.perf_counter() - t0
    return s.n * steps / wall, (s.n_builds - b0) / steps, (s.pair_steps - ps0) / (steps * s.n)


def stream_bandwidth(nbytes: float = 1.0e9) -> float:
    """Bytes/s of a one-thread copy (read + write counted) over arrays far beyond the caches."""
    a = np.ones(int(nbytes / 16))
    b = np.empty_like(a)
    best = 0.0
    for _ in range(3):
        t0 = time.perf_counter()
        np.copyto(b, a)
        best = max(best, 2 * a.nbytes / (time.perf_counter() - t0))
    return best


def bytes_per_particle_step(entries: float) -> float:
    """Bytes the fused one-thread step streams per particle, each array once (partner reads are cache hits).

    r, v: read + write 48 each; accumulator: read + write 48; reference position 24; affine integral read +
    write 16; 1/m, r_i, m_i 24; wall flag 1; row offset 8; entries 5 bytes each (index + code). F itself is
    written only at a run's last step.
    """
    return 48 + 48 + 48 + 24 + 16 + 24 + 1 + 8 + 5.0 * entries


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sizes", type=int, nargs="+", default=None, help="particle counts (default 2000 20000 200000)")
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--particle-steps", type=float, default=None, help="per measurement (default 1e8; quick 3e7)")
    ap.add_argument("--repeat", type=int, default=3, help="alternating runs of each code (best and median shown)")
    ap.add_argument("--skin", type=float, default=None, help="dem's Verlet skin in diameters (default: the scenes')")
    ap.add_argument("--lammps-skin", type=float, default=0.1, help="LAMMPS's neighbor skin in diameters")
    ap.add_argument("--quick", action="store_true", help="N = 2000 and 20000, 3e7 particle-steps each")
    ap.add_argument("--no-lammps", action="store_true")
    ap.add_argument("--spin", action="store_true", help="idle threads and MPI ranks busy-wait (default: sleep/yield)")
    ap.add_argument(
        "--json",
        metavar="FILE",
        default=None,
        help="also write the table as JSON rows (N, threads, dem_best, dem_median, lammps_best, ...)",
    )
    a = ap.parse_args(argv)
    skin = SimpleShear().skin if a.skin is None else a.skin
    sizes = a.sizes or ([2000, 20000] if a.quick else [2000, 20000, 200000])
    psteps = a.particle_steps or (3e7 if a.quick else 1e8)
    if a.repeat < 1 or psteps <= 0 or min(sizes) < 100 or min(a.threads) < 1:
        print(
            "dem_throughput: need --repeat >= 1, --particle-steps > 0, --sizes >= 100, --threads >= 1", file=sys.stderr
        )
        return 2
    import dem_lammps

    lmp = None if a.no_lammps else dem_lammps.lammps_binary()
    if lmp is None:
        print(
            "LAMMPS column skipped: "
            + ("--no-lammps given" if a.no_lammps else "`lmp` not found (Debian: apt-get install -y lammps)")
        )
    bw = stream_bandwidth()
    print(
        f"# {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, {os.cpu_count()} CPUs, numba "
        f"{numba.__version__} ({numba.config.THREADING_LAYER} layer), one-thread copy bandwidth {bw / 1e9:.1f} GB/s; "
        f"OMP_WAIT_POLICY={os.environ.get('OMP_WAIT_POLICY')}, "
        f"OMPI_MCA_mpi_yield_when_idle={os.environ.get('OMPI_MCA_mpi_yield_when_idle')}"
    )
    print(
        f"# phi 0.5, e 0.9, k* 2e5, skin {skin} d (LAMMPS {a.lammps_skin} d); {psteps:.2g} particle-steps per "
        "measurement; "
        f"best of {a.repeat} alternating (median in brackets)"
    )
    hdr = (
        f"{'N':>7} {'thr':>3} {'dem best':>9} {'(median)':>9} {'LAMMPS best':>11} {'(median)':>9} "
        f"{'dem/LAMMPS':>10} {'ns/ps':>6} {'rebuild/step':>12} {'B/ps':>5} {'BW-limit':>9} {'load':>11}"
    )
    print(hdr)
    cost: dict[int, float] = {}
    rows: list[dict] = []
    for n in sizes:
        s, state = start_state(n, skin)
        steps = max(200, int(psteps / n))
        for th in a.threads:
            l0 = loadavg()
            dem_r, lmp_r = [], []
            rb = ent = 0.0
            for _ in range(a.repeat):
                r, rb, ent = measure_dem(s, state, th, steps)
                dem_r.append(r)
                if lmp is not None:
                    s.load_state({k: np.copy(v) for k, v in state.items()})
                    out = dem_lammps.run_lammps(
                        s, rho=1.0, e=0.9, gammadot=1.0, steps=steps, procs=th, skin=a.lammps_skin
                    )
                    lmp_r.append(out["particle_steps_per_s"])
            best = max(dem_r)
            if th == 1:
                cost[n] = 1e9 / best
            bps = bytes_per_particle_step(ent)
            lcol = (
                f"{max(lmp_r):>11.3g} {'(' + format(statistics.median(lmp_r), '.3g') + ')':>9}"
                if lmp_r
                else f"{'-':>11} {'':>9}"
            )
            ratio = f"{best / max(lmp_r):>10.2f}" if lmp_r else f"{'-':>10}"
            rows.append(
                {
                    "N": n,
                    "threads": th,
                    "dem_best": best,
                    "dem_median": statistics.median(dem_r),
                    "lammps_best": max(lmp_r) if lmp_r else None,
                    "lammps_median": statistics.median(lmp_r) if lmp_r else None,
                    "ns_per_particle_step": 1e9 * th / best,
                    "rebuilds_per_step": rb,
                    "load": f"{l0}-{loadavg()}",
                }
            )
            print(
                f"{n:>7} {th:>3} {best:>9.3g} {'(' + format(statistics.median(dem_r), '.3g') + ')':>9} {lcol} "
                f"{ratio} {1e9 * th / best:>6.1f} {rb:>12.4f} {bps:>5.0f} {bw / bps:>9.3g} "
                f"{l0 + '-' + loadavg():>11}",
                flush=True,
            )
    if len(cost) > 1:
        lo, hi = min(cost.values()), max(cost.values())
        print(
            f"# one-thread cost per particle-step {', '.join(f'N={k}: {v:.1f} ns' for k, v in cost.items())}; "
            f"max/min {hi / lo:.2f} (goal <= 1.5)"
        )
    if a.json:
        import json

        Path(a.json).write_text(
            json.dumps(
                {"date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), "copy_bandwidth": bw, "rows": rows},
                indent=1,
            )
            + "\n"
        )
    print(
        "# ns/ps: thread-nanoseconds per particle-step; B/ps: bytes streamed per particle-step (one-thread sweep);"
        " BW-limit: particle-steps/s that the copy bandwidth alone allows"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
