"""Shared fixtures of the OpenFOAM tests: skip cleanly when the solver is not built."""

from __future__ import annotations

import pytest

from pydriver.foam import env as foam_env


def pytest_collection_modifyitems(config, items):
    for item in items:
        if "openfoam" not in item.keywords:
            continue
        missing = foam_env.missing_build(closures_only=item.path.name == "test_closures.py")
        if missing is not None:
            item.add_marker(
                pytest.mark.skip(
                    reason=f"the project's OpenFOAM build is missing ({missing}): run `python3 -m pydriver setup`"
                )
            )
