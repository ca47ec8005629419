"""`pydriver` command line: setup, tests, theory, OpenFOAM runs, DEM runs and the paper's reproduction.

Exit codes (pydriver.arguments; the README's table): 0 done; 1 a run or a sweep's case failed, or the disk is
full; 2 bad input, refused before anything ran, in one line naming the parameter, its value and the allowed
range (no traceback); 3 no steady state; 130 interrupted (Ctrl-C), with what was complete kept and resumable.
"""

from __future__ import annotations

import argparse
import importlib
import math
import os
import sys
import warnings
from collections.abc import Sequence

from pydriver import __version__
from pydriver.arguments import (
    EXIT_BAD_INPUT,
    EXIT_FAILED,
    EXIT_INTERRUPTED,
    EXIT_NO_STEADY_STATE,
    OneLineParser,
    UsageError,
    add_set_option,
    forget_interrupt_seen_in_exec,
    number,
)


def _build_parser() -> OneLineParser:
    from pydriver.theory.closures import G0_FORMS, K_FORMS, MU_FORMS
    from pydriver.theory.homogeneous import MODELS
    from pydriver.theory.validation import PHI_MAX

    parser = OneLineParser(prog="pydriver", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"pydriver {__version__}")
    parser.epilog = (
        "exit codes: 0 done, 1 a run or a case failed (or a full disk), 2 bad input (nothing ran), "
        "3 no steady state, 130 interrupted"
    )
    sub = parser.add_subparsers(dest="command", required=True, parser_class=OneLineParser)

    setup = sub.add_parser("setup", help="install and build everything (idempotent; seconds when done)")
    setup.add_argument("--with-paraview", action="store_true", help="also Debian's paraview and xvfb (overlay test)")
    test = sub.add_parser("test", help="run the test suite (pytest); extra arguments go to pytest")
    test.add_argument("pytest_args", nargs=argparse.REMAINDER)

    theory = sub.add_parser("theory", help="kinetic-theory answers without OpenFOAM")
    theory_sub = theory.add_subparsers(dest="scene", required=True, parser_class=OneLineParser)
    shear = theory_sub.add_parser("simple-shear", help="steady homogeneous simple shear (T*, p*, tau*, mu, K)")
    shear.add_argument("--phi", required=True, type=number("phi", 0.0, PHI_MAX))
    shear.add_argument("--e", required=True, type=number("e", 0.0, 1.0, high_open=False))
    shear.add_argument("--model", choices=MODELS, default="kt")
    stiff = shear.add_mutually_exclusive_group()
    stiff.add_argument("--kstar", type=number("kstar", 0.0, math.inf), help="k_n/(rho d^3 gammadot^2); MKT default 1e5")
    stiff.add_argument(
        "--tc-gammadot",
        type=number("tc-gammadot", 0.0, math.inf),
        help="gammadot * t_c, the contact time given directly",
    )
    shear.add_argument("--g0", choices=G0_FORMS, default="torquato")
    shear.add_argument("--mu-form", choices=MU_FORMS, default="gd99")
    shear.add_argument("--k-form", choices=K_FORMS, default="exponential")
    shear.add_argument("--json", action="store_true")

    for name, helptext in (
        ("run", "run a scene with the OpenFOAM solver"),
        ("dem", "run a scene with the bundled DEM"),
    ):
        passthrough = sub.add_parser(name, help=helptext, add_help=False)
        passthrough.add_argument("args", nargs=argparse.REMAINDER)

    scene = sub.add_parser("scene", help="the one scene model: fields, units, derived quantities")
    scene_sub = scene.add_subparsers(dest="action", required=True, parser_class=OneLineParser)
    show = scene_sub.add_parser("show", help="print a scene with its derived quantities and units")
    show.add_argument("name", help="simple-shear, plane-shear or cooling")
    add_set_option(show, "change a field of the scene (pydriver/theory/scene.py)")
    show.add_argument("--json", action="store_true")

    compare = sub.add_parser("compare", help="one scene on several engines, side by side, with the 2-sigma verdict")
    compare.add_argument("name", help="simple-shear, plane-shear or cooling")
    compare.add_argument(
        "--engines",
        default="theory,openfoam,dem",
        help="comma-separated: theory, openfoam, dem, lammps (default theory,openfoam,dem)",
    )
    compare.add_argument(
        "--model-set", default="kt,mkt,ekt", help="the continuum models run on theory and openfoam (default kt,mkt,ekt)"
    )
    add_set_option(
        compare,
        "a field of the scene, the continuum model, granularFoam's or the DEM's numerics "
        "(a key two declare takes a prefix: foam.processes, dem.processes)",
    )
    compare.add_argument("--out", default=None, help="keep the runs' files here (default: a temporary folder)")
    compare.add_argument("--json", action="store_true")

    sweep = sub.add_parser("sweep", help="run a parameter sweep from a TOML file (resumable)")
    sweep.add_argument("file", help="sweep file: scene, model, [parameters] (see docs/sweeps.md)")
    sweep.add_argument("--out", default=None, help="output folder (default: runs/<file stem>)")
    sweep.add_argument("--workers", type=int, default=1, help="cases run at once (default 1)")
    sweep.add_argument("--retry-failed", action="store_true", help="rerun the cases recorded as failed")
    sweep.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDRESS",
        help="run the cases on a dask.distributed scheduler: tcp://HOST:PORT or a scheduler file "
        "(the output folder must be shared with the workers; docs/sweeps.md)",
    )
    sweep.add_argument("--json", action="store_true")

    stability = sub.add_parser("stability", help="the solver and the DEM over extreme and stiff cases")
    level = stability.add_mutually_exclusive_group()  # both at once would silently run the full matrix
    level.add_argument("--quick", action="store_true", help="the test suite's subset (default)")
    level.add_argument("--full", action="store_true", help="every corner, 640-cell meshes included")
    stability.add_argument("--out", default="results/stability", help="output folder")
    stability.add_argument("--json", action="store_true")

    reproduce = sub.add_parser("reproduce", help="reproduce the paper's comparisons: figures and report")
    size = reproduce.add_mutually_exclusive_group()
    size.add_argument("--quick", action="store_true", help="default: small sizes, minutes")
    size.add_argument("--full", action="store_true", help="the paper's sizes, hours")
    reproduce.add_argument("--out", default="results", help="output folder (default: results)")
    add_set_option(reproduce, "change one size of the chosen level, e.g. dem_shear_strain=50 (the report says so)")
    report = sub.add_parser(
        "report", help="the versioned stores of DEM runs and the pages rendered from them (docs/report.md)"
    )
    report_sub = report.add_subparsers(dest="action", required=True, parser_class=OneLineParser)
    collect = report_sub.add_parser(
        "collect",
        help="merge the finished DEM simple-shear (and plane-shear) cases of sweep output folders into the stores "
        "(atomic, idempotent)",
    )
    collect.add_argument("folders", nargs="+", metavar="SWEEP_DIR")
    collect.add_argument("--to", default="docs/data/dem-simple-shear.csv", help="the simple-shear store (CSV)")
    collect.add_argument(
        "--to-plane",
        default=None,
        help="the plane-shear store (CSV; its profiles beside it): default dem-plane-shear.csv beside --to",
    )
    collect.add_argument(
        "--commit",
        default=None,
        help="the commit the runs ran at, for cases that do not record it (sweeps record it since 78c2780)",
    )
    kmap = report_sub.add_parser("kmap", help="render the k* map page and its regime figure from the store")
    kmap.add_argument("--data", default="docs/data/dem-simple-shear.csv", help="the store (CSV)")
    kmap.add_argument("--to", default="docs/kstar-map.md", help="the page (Markdown)")
    kmap.add_argument("--figure", default=None, help="the figure (default: figures/kstar-regime-map.png beside it)")
    results = report_sub.add_parser("results", help="render the results page (docs/results.md) from the stores")
    results.add_argument("--data", default="docs/data", help="the folder of the stores (dem-simple-shear.csv, ...)")
    results.add_argument("--to", default="docs/results.md", help="the page (Markdown)")
    results.add_argument("--figures", default=None, help="the figures' folder (default: figures/ beside the page)")
    results.add_argument(
        "--no-plane-models",
        action="store_true",
        help="leave out the plane-shear cores' continuum solves (quicker; the page says so)",
    )
    calibrated = report_sub.add_parser("calibrated", help="render the calibrated-closures page from the store")
    calibrated.add_argument("--data", default="docs/data/dem-simple-shear.csv", help="the simple-shear store (CSV)")
    calibrated.add_argument("--to", default="docs/calibrated-closures.md", help="the page (Markdown)")
    calibrated.add_argument(
        "--plane",
        default=None,
        help="the plane-shear store (CSV) whose boxes the closures are judged on too, through granularFoam",
    )
    return parser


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
    try:
        parser = _build_parser()
        if argv[:1] in (["run"], ["dem"]):  # their own parsers take every argument, options first included
            return _passthrough("pydriver.foam.command" if argv[0] == "run" else "dem.cli", argv[1:])
        args = parser.parse_args(argv)
        if args.command == "setup":
            from pydriver import setup_env

            return setup_env.main(["--with-paraview"] if args.with_paraview else [])
        if args.command == "test":
            return _run_tests(args.pytest_args)
        if args.command == "theory":
            from pydriver.theory.command import print_simple_shear

            steady = print_simple_shear(
                args.phi,
                args.e,
                args.model,
                args.kstar,
                args.tc_gammadot,
                args.g0,
                args.mu_form,
                args.k_form,
                args.json,
            )
            return 0 if steady else EXIT_NO_STEADY_STATE
        if args.command == "run":
            return _passthrough("pydriver.foam.command", args.args)
        if args.command == "dem":
            return _passthrough("dem.cli", args.args)
        if args.command == "scene":
            from pydriver.study import compare_engines

            return compare_engines.show_command(args.name, args.sets, args.json)
        if args.command == "compare":
            from pydriver.study import compare_engines

            return compare_engines.compare_command(
                args.name, args.engines, args.model_set, args.sets, args.out, args.json
            )
        if args.command == "sweep":
            from pydriver.study import commands

            return commands.sweep(args.file, args.out, args.workers, args.retry_failed, args.json, args.scheduler)
        if args.command == "stability":
            from pydriver.study import commands

            return commands.stability(args.out, "full" if args.full else "quick", args.json)
        if args.command == "report":
            return _report(args)
        if args.command == "reproduce":
            from pydriver.study.reproduce import reproduce

            bad = [item for item in args.sets if "=" not in item]
            if bad:
                raise UsageError(f"--set {bad[0]!r}: expected KEY=VALUE", "pydriver reproduce")
            return reproduce(
                out=args.out,
                size="full" if args.full else "quick",
                overrides=dict(item.split("=", 1) for item in args.sets),
            )
    except UsageError as exc:  # argparse's complaint, as one line
        print(exc.line(), file=sys.stderr)
        return EXIT_BAD_INPUT
    except ValueError as exc:  # ParameterError and the DEM's range errors: one line, no traceback
        print(f"pydriver: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except OSError as exc:  # an unwritable or full output folder: say which file, write nothing half-done
        where = exc.filename or _output_folder(argv)  # a failed write() names no file: the folder, then
        print(f"pydriver: error: cannot write {where}: {exc.strerror or exc}", file=sys.stderr)
        return EXIT_FAILED
    except KeyboardInterrupt:  # Ctrl-C: one line, not a traceback; complete cases and checkpoints are kept
        forget_interrupt_seen_in_exec()
        print(f"pydriver: interrupted{_resumes(argv)}", file=sys.stderr)
        return EXIT_INTERRUPTED
    parser.error(f"unknown command {args.command}")


def _report(args: argparse.Namespace) -> int:
    """`pydriver report collect | kmap | results | calibrated`."""
    from pathlib import Path

    from pydriver.report import kstar_map
    from pydriver.report.store import case_dirs

    if args.action == "collect":
        counts = kstar_map.collect(args.folders, args.to, args.commit)
        print(f"{args.to}: " + ", ".join(f"{n} {what}" for what, n in counts.items()))
        from pydriver.report import plane_shear_store, results_page

        to_plane = Path(args.to_plane) if args.to_plane else Path(args.to).parent / results_page.PLANE_STORE
        if to_plane.exists() or any(_is_plane_dem(case) for f in args.folders for case in case_dirs(Path(f))):
            plane = plane_shear_store.collect(args.folders, to_plane, args.commit)  # no store made for none
            print(f"{to_plane}: " + ", ".join(f"{n} {what}" for what, n in plane.items()))
        return 0
    if args.action == "kmap":
        points = kstar_map.render(args.data, args.to, args.figure)
        print(f"{args.to}: {len(points)} point(s) judged")
        return 0
    if args.action == "results":
        from pydriver.report import results_page

        page = results_page.render(args.data, args.to, args.figures, plane_models=not args.no_plane_models)
        print(f"{page}: rendered from {args.data}")
        return 0
    from pydriver.report import calibrated_closures

    if not Path(args.data).is_file():
        raise ValueError(f"--data {args.data!r}: no such store (the simple-shear CSV)")
    if args.plane is not None and not Path(args.plane).is_file():
        raise ValueError(f"--plane {args.plane!r}: no such store (the plane-shear CSV)")
    calibrated_closures.render(args.data, args.to, plane=args.plane)
    print(f"{args.to}: rendered from {args.data}" + (f" and {args.plane}" if args.plane else ""))
    return 0


def _is_plane_dem(case: object) -> bool:
    """Whether a finished case folder holds a DEM plane-shear run (report collect's plane store)."""
    import json
    from pathlib import Path

    record = json.loads((Path(str(case)) / "result.json").read_text())
    return record.get("scene") == "plane-shear" and record.get("model") == "dem"


def _output_folder(argv: list[str]) -> str:
    """The output folder named on the command line (--case, --out), else what the command writes by default."""
    for flag in ("--case", "--out"):
        for i, item in enumerate(argv):
            if item == flag and i + 1 < len(argv):
                return argv[i + 1]
            if item.startswith(flag + "="):
                return item.split("=", 1)[1]
    return "the output folder (runs/ by default)"


def _resumes(argv: list[str]) -> str:
    if argv[:1] in (["sweep"], ["reproduce"], ["stability"]):
        return ": the cases completed are kept, and rerunning the same command resumes the rest"
    if argv[:1] == ["dem"]:
        return ": rerunning the same command with the same --out continues from the last checkpoint"
    return ""


if __name__ == "__main__":
    sys.exit(main())
