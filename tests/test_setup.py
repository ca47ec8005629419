"""The setup is idempotent: once done, a second run performs no step (no download, no build, no pip)."""

from __future__ import annotations

import pytest

from pydriver import setup_env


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
