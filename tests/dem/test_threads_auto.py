"""threads = 0 (auto): one thread below dem.sampling.AUTO_THREADS_FROM particles, every core from there (the
crossover measured on the idle 2-core machine, docs/dem.md); a run records the count it ran."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from dem.sampling import AUTO_THREADS_FROM, auto_threads


@pytest.mark.parametrize(
    ("n", "particles", "most", "expected"),
    [
        (0, AUTO_THREADS_FROM - 1, 2, 1),
        (0, AUTO_THREADS_FROM, 2, 2),
        (0, 200_000, 16, 16),
        (0, 0, 4, 1),  # the particle count unknown: one thread
        (3, 10, 2, 3),  # a count given is kept (set_threads caps it at numba's, said in a warning)
        (1, 10**6, 8, 1),
    ],
)
def test_auto_picks_one_thread_below_the_crossover_and_every_core_from_it(
    n: int, particles: int, most: int, expected: int
) -> None:
    assert auto_threads(n, particles, most) == expected


def test_a_small_run_with_threads_auto_runs_and_records_one_thread(tmp_path: Path) -> None:
    out = tmp_path / "run"
    cmd = [sys.executable, "-m", "pydriver", "dem", "simple-shear", "--set", "particles=64", "strain=0.2",
           "threads=0", "--out", str(out), "--json", "--quiet"]  # fmt: skip
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert json.loads((out / "metadata.json").read_text())["threads"] == 1


def test_a_negative_thread_count_names_the_range_in_one_line() -> None:
    done = subprocess.run(
        [sys.executable, "-m", "pydriver", "dem", "simple-shear", "--set", "threads=-1"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 2
    assert done.stderr.strip() == "dem: error: threads=-1 is out of range: allowed integer 0 <= threads <= 1024"
