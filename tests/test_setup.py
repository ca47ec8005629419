"""The setup is idempotent: once done, a second run performs no step (no download, no build, no pip)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from pydriver import setup_env

REPO = Path(__file__).resolve().parents[1]


def test_second_setup_runs_no_step(monkeypatch: pytest.MonkeyPatch) -> None:
    setup_env.setup(verbose=False)  # brings the machine up to date if a source changed meanwhile

    def refuse(step: str, *args: object, **kwargs: object) -> None:
        raise AssertionError(f"setup step '{step}' ran again although its stamp is current")

    monkeypatch.setattr(setup_env, "_run", refuse)
    setup_env.setup(verbose=False)


def test_failed_step_names_the_step_and_the_remedy() -> None:
    with pytest.raises(
        setup_env.SetupError, match=r"(?s)step .demo. failed with exit code 3:.*some output.*-> do this"
    ):
        setup_env._run("demo", "echo some output; exit 3", "do this")


@pytest.mark.parametrize("to_group", [True, False], ids=["terminal-ctrl-c", "sigint-to-setup-only"])
def test_ctrl_c_lets_the_running_step_clean_up_and_exits_130_in_one_line(tmp_path: Path, to_group: bool) -> None:
    """Ctrl-C during a step (apt-get, wmake, pip): the step's program gets the SIGINT and its time to stop
    (subprocess.run SIGKILLed it 0.25 s later: apt and dpkg killed so leave dpkg half-configured), the setup
    says one line and exits 130, no traceback. The step here takes 0.5 s to clean up after SIGINT."""
    started, cleaned = tmp_path / "started", tmp_path / "cleaned"
    step = f"trap 'kill $!; sleep 0.5; echo done > {cleaned}; exit 130' INT; touch {started}; sleep 60 & wait $!"
    script = (
        "import sys\n"
        "from pydriver import setup_env\n"
        f"setup_env.setup = lambda **kw: setup_env._run('demo', {step!r}, 'hint')\n"
        "sys.exit(setup_env.main([]))\n"
    )
    proc = subprocess.Popen(
        [sys.executable, "-c", script],
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),  # as a terminal leaves it
    )
    deadline = time.monotonic() + 60
    while not started.exists():
        assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
        time.sleep(0.05)
    time.sleep(0.2)  # the step is in its `wait`
    if to_group:
        os.killpg(proc.pid, signal.SIGINT)
    else:
        os.kill(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130 and err.strip().splitlines() == [
        "setup: interrupted: the steps completed are kept, and rerunning the same command continues"
    ], err
    assert cleaned.read_text().strip() == "done"  # the step finished its clean-up
