"""A theory backend whose cases wait at a gate, so a test can SIGKILL the worker while a case is running.

Imported by the test and, through GatePlugin, by every dask worker process (also one restarted after a
kill): a case writes `<gate>/<case_id>@<pid>.running`, waits until `<gate>/release` exists, then gives
the closures' answer (pydriver.study.backends.TheoryBackend) unchanged."""

from __future__ import annotations

import os
import time
from pathlib import Path
from typing import Any

from distributed import WorkerPlugin

from pydriver.study.backends import BACKENDS, TheoryBackend

NAME = "theory-gated"
GATE_TIMEOUT_S = 60.0


class GatedTheory(TheoryBackend):
    name = NAME

    def __init__(self, gate: Path) -> None:
        self.gate = gate

    def run(self, scene: str, model: str, params: dict[str, Any], case_dir: Path) -> dict[str, Any]:
        case_id = case_dir.name.removesuffix(".partial")
        (self.gate / f"{case_id}@{os.getpid()}.running").touch()
        start = time.monotonic()
        while not (self.gate / "release").exists():
            if time.monotonic() - start > GATE_TIMEOUT_S:
                raise RuntimeError("the test never opened the gate")
            time.sleep(0.02)
        return super().run(scene, model, params, case_dir)


def install(gate: Path) -> None:
    BACKENDS[NAME] = GatedTheory(gate)


class GatePlugin(WorkerPlugin):
    """Installs the gated backend in each worker, those started later (after a kill) included."""

    name = "pydriver-test-gate"

    def __init__(self, gate: str) -> None:
        self.gate = gate

    def setup(self, worker: Any) -> None:
        install(Path(self.gate))
