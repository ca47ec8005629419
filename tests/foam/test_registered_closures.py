"""One closures object per mesh, registered in the object registry: the solver and every Johnson-Jackson wall
condition share it, so granularProperties is read once and a warning about it is given once (before, every
updateCoeffs of every wall patch re-read the dictionary and repeated its warnings: 905 times in this 10-cell
run). The steady answer is the one without the ignored entry, bit for bit."""

from __future__ import annotations

import re
import warnings

import numpy as np
import pytest

from pydriver.foam import case_writer, scenes
from pydriver.foam import command as run_cli
from pydriver.foam import read as foam_read

pytestmark = pytest.mark.openfoam


def test_warning_given_once_and_answer_unchanged(tmp_path):
    p = scenes.resolve("plane-shear", "kt", {"cells": 10})
    cases = []
    for name, extra in (("plain", ""), ("extra", "kn          [1 0 -2 0 0 0 0] 1000;\n")):
        case = case_writer.write_case(p, tmp_path / name)
        props = case / "constant" / "granularProperties"
        props.write_text(re.sub(r"^(model .*)$", r"\1\n" + extra, props.read_text(), count=1, flags=re.M))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            out = run_cli.run_existing(case, show_progress=False)
        assert out["steady"] is True
        cases.append(case)
    log = (cases[1] / "log.granularFoam").read_text()
    assert log.count("entry 'kn' is used by model MKT only") == 1
    t0, t1 = foam_read.latest_time(cases[0]), foam_read.latest_time(cases[1])
    assert t0 == t1
    for field in ("alpha", "Theta", "U"):
        a = foam_read.read_internal_field(cases[0], t0, field)
        b = foam_read.read_internal_field(cases[1], t1, field)
        assert np.array_equal(a, b), field
