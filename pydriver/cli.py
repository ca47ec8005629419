"""`pydriver` command line: setup, tests, theory, OpenFOAM runs, DEM runs and the paper's reproduction.

Bad input exits 2 with one line naming the parameter, its value and the allowed range (no traceback);
"no steady state" exits 3.
"""

from __future__ import annotations

import argparse
import importlib
import json
import math
import os
import sys
import warnings
from typing import Callable, NoReturn, Sequence

from pydriver import __version__

EXIT_BAD_INPUT = 2
EXIT_NO_STEADY_STATE = 3


class _Parser(argparse.ArgumentParser):
    """argparse with a one-line error and exit code 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")


def number(name: str, low: float, high: float, low_open: bool = True, high_open: bool = True
           ) -> Callable[[str], float]:
    """An argparse type: a float inside an interval, with an error that names the range."""
    lo, hi = ("(" if low_open else "["), (")" if high_open else "]")
    hi_text = "inf" if math.isinf(high) else f"{high:g}"
    allowed = f"{lo}{low:g}, {hi_text}{hi}"

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} = {text!r} is not a number: allowed {allowed}") from None
        inside = (value > low if low_open else value >= low) and (value < high if high_open else value <= high)
        if not (math.isfinite(value) and inside):
            raise argparse.ArgumentTypeError(f"{name} = {value:g} is out of range: allowed {allowed}")
        return value

    return parse


def _build_parser() -> _Parser:
    from pydriver.closures import G0_FORMS, K_FORMS, MU_FORMS
    from pydriver.homogeneous import MODELS
    from pydriver.validation import PHI_MAX

    parser = _Parser(prog="pydriver", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"pydriver {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    sub.add_parser("setup", help="install and build everything (idempotent; seconds when done)")
    test = sub.add_parser("test", help="run the test suite (pytest); extra arguments go to pytest")
    test.add_argument("pytest_args", nargs=argparse.REMAINDER)

    theory = sub.add_parser("theory", help="kinetic-theory answers without OpenFOAM")
    theory_sub = theory.add_subparsers(dest="scene", required=True, parser_class=_Parser)
    shear = theory_sub.add_parser("simple-shear", help="steady homogeneous simple shear (T*, p*, tau*, mu, K)")
    shear.add_argument("--phi", required=True, type=number("phi", 0.0, PHI_MAX))
    shear.add_argument("--e", required=True, type=number("e", 0.0, 1.0, high_open=False))
    shear.add_argument("--model", choices=MODELS, default="kt")
    stiff = shear.add_mutually_exclusive_group()
    stiff.add_argument("--kstar", type=number("kstar", 0.0, math.inf),
                       help="k_n/(rho d^3 gammadot^2); MKT default 1e5")
    stiff.add_argument("--tc-gammadot", type=number("tc-gammadot", 0.0, math.inf),
                       help="gammadot * t_c, the contact time given directly")
    shear.add_argument("--g0", choices=G0_FORMS, default="torquato")
    shear.add_argument("--mu-form", choices=MU_FORMS, default="gd99")
    shear.add_argument("--k-form", choices=K_FORMS, default="exponential")
    shear.add_argument("--json", action="store_true")

    for name, helptext in (("run", "run a scene with the OpenFOAM solver"),
                           ("dem", "run a scene with the bundled DEM")):
        passthrough = sub.add_parser(name, help=helptext, add_help=False)
        passthrough.add_argument("args", nargs=argparse.REMAINDER)

    sweep = sub.add_parser("sweep", help="run a parameter sweep from a TOML file (resumable)")
    sweep.add_argument("file", help="sweep file: scene, model, [parameters] (see docs/sweeps.md)")
    sweep.add_argument("--out", default=None, help="output folder (default: runs/<file stem>)")
    sweep.add_argument("--workers", type=int, default=1, help="cases run at once (default 1)")
    sweep.add_argument("--retry-failed", action="store_true", help="rerun the cases recorded as failed")
    sweep.add_argument("--json", action="store_true")

    stability = sub.add_parser("stability", help="the solver and the DEM over extreme and stiff cases")
    stability.add_argument("--quick", action="store_true", help="the test suite's subset (default)")
    stability.add_argument("--full", action="store_true", help="every corner, 640-cell meshes included")
    stability.add_argument("--out", default="results/stability", help="output folder")
    stability.add_argument("--json", action="store_true")

    reproduce = sub.add_parser("reproduce", help="reproduce the paper's comparisons: figures and report")
    size = reproduce.add_mutually_exclusive_group()
    size.add_argument("--quick", action="store_true", help="default: small sizes, minutes")
    size.add_argument("--full", action="store_true", help="the paper's sizes, hours")
    reproduce.add_argument("--out", default="results", help="output folder (default: results)")
    return parser


def _theory_simple_shear(args: argparse.Namespace) -> int:
    from pydriver.homogeneous import simple_shear

    kstar = args.kstar
    if args.model == "mkt" and kstar is None and args.tc_gammadot is None:
        kstar = 1e5
    state = simple_shear(args.phi, args.e, args.model, tau=args.tc_gammadot if args.model == "mkt" else None,
                         kstar=kstar if args.model == "mkt" else None, g0_form=args.g0,
                         mu_form=args.mu_form, k_form=args.k_form)
    if args.json:
        out = state.as_dict()
        out["kstar"] = kstar if args.model == "mkt" else None
        print(json.dumps({k: (None if isinstance(v, float) and not math.isfinite(v) else v)
                          for k, v in out.items()}))
    else:
        stiffness = f", k* = {kstar:g}" if kstar else (f", gammadot t_c = {state.tau:g}" if args.model == "mkt" else "")
        print(f"simple shear, {args.model.upper()}, phi = {state.phi:g}, e = {state.e:g}{stiffness}")
        if state.steady:
            print(f"  T*  = {state.T_star:.6g}   (T/(gammadot d)^2; KT: {state.T_star_kt:.6g})")
            print(f"  p*  = {state.p_star:.6g}   tau* = {state.tau_star:.6g}   mu = {state.mu:.6g}   K = {state.K:.6g}")
        else:
            print(f"  {state.reason}")
    return 0 if state.steady else EXIT_NO_STEADY_STATE


def _sweep(args: argparse.Namespace) -> int:
    from pathlib import Path

    from pydriver.sweeps import load_sweep, run_sweep

    sweep = load_sweep(args.file)
    out = Path(args.out) if args.out else Path("runs") / Path(args.file).stem
    summary = run_sweep(sweep, out, workers=args.workers, retry_failed=args.retry_failed,
                        progress=not args.json)
    if args.json:
        print(json.dumps(summary.as_dict()))
    else:
        print(f"sweep {args.file}: {summary.cases_total} cases, {summary.cases_done} run, "
              f"{summary.cases_skipped} found complete, {summary.cases_failed} failed; table {summary.table}")
        for failure in summary.failures:
            print(f"  failed: {failure['case_id']}: {failure['reason']}")
        for text in summary.warnings:
            print(f"  warning (some cases): {text}")
    return 0


def _stability(args: argparse.Namespace) -> int:
    from pathlib import Path

    from pydriver.stability import run_matrix, summary_markdown

    rows = run_matrix(args.out, "full" if args.full else "quick")
    text = summary_markdown(rows)
    if args.json:
        counts: dict[str, int] = {}
        for r in rows:
            counts[r["outcome"]] = counts.get(r["outcome"], 0) + 1
        print(json.dumps({"cases": len(rows), "outcomes": counts, "table": str(Path(args.out) / "stability.csv")}))
    else:
        print(text)
    return 1 if any(r["outcome"] == "error" for r in rows) else 0


def _passthrough(module: str, argv: Sequence[str]) -> int:
    try:
        entry = importlib.import_module(module)
    except ModuleNotFoundError as exc:
        print(f"pydriver: '{module}' is not available in this checkout ({exc})", file=sys.stderr)
        return 1
    return int(entry.main(list(argv)))


def _run_tests(pytest_args: list[str]) -> int:
    import pytest

    from pydriver.setup_env import REPO

    os.chdir(REPO)  # pyproject's testpaths and markers apply wherever the command is typed
    return int(pytest.main(pytest_args))


def main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv[:1] == ["test"]:  # everything after `test` belongs to pytest, options included
        return _run_tests(argv[1:])
    shown: set[str] = set()

    def show_once(message: Warning | str, *_args: object, **_kwargs: object) -> None:
        if str(message) not in shown:  # one line per distinct warning, however often the library repeats it
            shown.add(str(message))
            print(f"warning: {message}", file=sys.stderr)

    warnings.simplefilter("always")
    warnings.simplefilter("ignore", ResourceWarning)  # interpreter housekeeping, not the user's business
    warnings.showwarning = show_once
    parser = _build_parser()
    try:
        if argv[:1] in (["run"], ["dem"]):  # their own parsers take every argument, options first included
            return _passthrough("pydriver.run_cli" if argv[0] == "run" else "dem.cli", argv[1:])
        args = parser.parse_args(argv)
        if args.command == "setup":
            from pydriver import setup_env

            return setup_env.main()
        if args.command == "test":
            return _run_tests(args.pytest_args)
        if args.command == "theory":
            return _theory_simple_shear(args)
        if args.command == "run":
            return _passthrough("pydriver.run_cli", args.args)
        if args.command == "dem":
            return _passthrough("dem.cli", args.args)
        if args.command == "sweep":
            return _sweep(args)
        if args.command == "stability":
            return _stability(args)
        if args.command == "reproduce":
            from pydriver.reproduce import reproduce

            return reproduce(out=args.out, size="full" if args.full else "quick")
    except ValueError as exc:  # ParameterError and the DEM's range errors: one line, no traceback
        print(f"pydriver: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except OSError as exc:  # an unwritable or full output folder: say which file, write nothing half-done
        print(f"pydriver: error: cannot write {exc.filename or ''}: {exc.strerror or exc}", file=sys.stderr)
        return 1
    parser.error(f"unknown command {args.command}")


if __name__ == "__main__":
    sys.exit(main())
