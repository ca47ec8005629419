"""Command line: `python -m dem {simple-shear,plane-shear,cooling} [--set KEY=VALUE ...] [--out DIR] [--json]`.

Also reached as `pydriver dem ...` (the driver calls dem.cli.main(sys.argv[2:])). Bad input gives one
line on stderr naming the parameter, its value and the allowed range, and exit code 2; a failed run or a
full disk 1; Ctrl-C 130. The run checkpoints every CHECKPOINT_WALL_S s of wall time into --out, and the
same command rerun into an --out holding a checkpoint continues from it (as --restart would).
"""

from __future__ import annotations

import argparse
import math
import sys
import time
import warnings
from dataclasses import fields
from pathlib import Path

from pydriver.arguments import OneLineParser, UsageError, forget_interrupt_seen_in_exec

ALIASES = {"N": "particles", "n": "particles", "k_n": "kn", "k*": "kstar", "restitution": "e"}
CHECKPOINT_WALL_S = 30.0  # a killed run loses at most about this much work; a checkpoint costs milliseconds


def _bad_input(message: str) -> UsageError:
    return UsageError(message, "dem")


def _parser() -> argparse.ArgumentParser:
    from .scenes import SCENES

    p = OneLineParser(
        prog="dem",
        description="Bundled numba DEM: linear spring-dashpot spheres "
        "(frictionless), Lees-Edwards simple shear, plane shear between particle walls, cooling.",
    )
    p.add_argument("scene", choices=sorted(SCENES), help="which scene to run")
    p.add_argument(
        "--set",
        action="append",
        default=[],
        nargs="+",
        metavar="KEY=VALUE",
        help="a scene key (pydriver.theory.scene, SI units) or a DEM numerics key (repeatable); see --keys",
    )
    p.add_argument("--out", default=None, help="output folder (default runs/dem/<scene>-<time>)")
    p.add_argument("--json", action="store_true", help="print one JSON object with the results on stdout")
    p.add_argument(
        "--restart",
        default=None,
        help="continue from a checkpoint.npz of the same parameters (an "
        "--out holding one continues from it without --restart)",
    )
    p.add_argument("--keys", action="store_true", help="list the --set keys with units, defaults and ranges, then exit")
    p.add_argument("--quiet", action="store_true", help="no progress output on stderr")
    p.add_argument(
        "--engine",
        choices=("dem", "lammps"),
        default="dem",
        help="dem (bundled numba) or lammps (mpirun -np processes lmp; --set processes=N)",
    )
    return p


def _coerce(cls, key: str, text: str):
    """A numerics key's value (the DEM's own fields: numbers, checked against their range at the dataclass's
    construction)."""
    md = {f.name: f for f in fields(cls)}[key].metadata
    rng = f"{'integer ' if md['int'] else ''}{md['lo']:g} {'<' if md['lo_open'] else '<='} {key} <= {md['hi']:g}"
    try:
        v = float(text)
    except ValueError:
        raise _bad_input(f"{key}={text!r} is not a number: allowed {rng}") from None
    if not math.isfinite(v):
        raise _bad_input(f"{key}={text!r} is not a finite number: allowed {rng}")
    if md["int"]:
        if v != int(v):
            raise _bad_input(f"{key}={text!r} is not an integer: allowed {rng}")
        return int(v)
    return v


GAS_KEYS = {
    "gas": "air (default) or none: the gas the dry-granular check judges (none: vacuum, or a scene "
    "meant in reduced units)",
    "gas_T": "gas temperature, K (default 293.15)",
    "gas_p": "gas pressure, Pa (default 101325)",
}


def allowed_keys(scene: str) -> dict[str, str]:
    """Every --set key of a scene with its doc: the scene's (pydriver.theory.scene), the DEM's numerics,
    `processes` (LAMMPS's ranks) and the gas keys."""
    from pydriver.theory.scene import specs

    from .scenes import SCENES

    cls = SCENES[scene]
    keys = {
        k: f"{s.doc} ({s.unit}; default {s.default!r}; allowed {s.allowed})" for k, s in specs(cls.SCENE_CLASS).items()
    }
    numerics = {f.name: f for f in fields(cls) if f.name in cls.numerics_keys()}
    keys.update(
        {
            k: f"{f.metadata['doc']} (default {f.default!r}; allowed [{f.metadata['lo']:g}, {f.metadata['hi']:g}])"
            for k, f in numerics.items()
        }
    )
    keys["processes"] = "MPI ranks of LAMMPS (--engine lammps; default 1)"
    keys.update(GAS_KEYS)
    return keys


def parse(argv: list[str]):
    """(scene parameters, namespace) from argv; raises UsageError with a one-line reason, or ParameterError
    (a ValueError) naming a scene key. The scene's keys (pydriver.theory.scene: SI units, t_c in s, simple
    shear's T0 in m^2/s^2) make the scene, validated once (a value is only typed here); the DEM's numerics
    keys go to its dataclass, which takes the scene as it is and checks the numerics and its own rules."""
    from pydriver.theory.scene import specs

    from .scenes import SCENES, _scene_kwargs

    ns = _parser().parse_args(argv)
    cls = SCENES[ns.scene]
    scene_cls = cls.SCENE_CLASS
    allowed = allowed_keys(ns.scene)
    numerics = set(cls.numerics_keys())
    physical: dict = {}
    kw: dict = {}
    gas: dict = {}
    ns.processes = 1
    for group in ns.set:
        for item in group:
            if "=" not in item:
                raise _bad_input(f"--set {item!r}: expected KEY=VALUE")
            k, v = item.split("=", 1)
            k = ALIASES.get(k.strip(), k.strip())
            if k == "processes":  # an engine setting (MPI ranks of LAMMPS), not a scene parameter
                ns.processes = _processes(v.strip(), ns.engine)
            elif k in GAS_KEYS:
                gas[k] = v.strip()
            elif k in numerics:
                kw[k] = _coerce(cls, k, v.strip())
            elif k in allowed:
                physical[k] = _typed(specs(scene_cls)[k].kind, v.strip())
            else:
                raise _bad_input(f"unknown key {k!r} for {ns.scene}: allowed keys {', '.join(allowed)}")
    ns.given = set(physical) | set(kw)
    ns.gas = _gas(gas)
    scene = scene_cls.from_dict(physical)
    return cls(**_scene_kwargs(scene), **kw, validated_scene=scene), ns


def _typed(kind: type, text: str):
    """A scene key's text as its field's kind (3e2 particles: 300), not range-checked: the scene's construction
    checks it, once, and refuses by name the text that is no number of that kind (2.5 particles), kept as text."""
    for convert in (int, float) if kind is int else (float,) if kind is float else ():
        try:
            value = convert(text)
        except ValueError:
            continue
        if kind is float or convert is int:
            return value
        return int(value) if float(value).is_integer() else text
    return text


def _gas(keys: dict[str, str]):
    """The gas state (T, p) judged around the run, or None with gas = none (default air: dem.runner.default_gas)."""
    from pydriver.theory.material import parse_gas

    from .runner import default_gas

    values: dict = {}
    for k, text in keys.items():
        if k == "gas":
            values[k] = text
            continue
        try:
            x = float(text)
        except ValueError:
            x = math.nan
        if not (math.isfinite(x) and x > 0):
            raise _bad_input(f"{k}={text!r} is out of range: allowed 0 < {k} < inf")
        values[k] = x
    return parse_gas(values, default_gas())


def _processes(text: str, engine: str) -> int:
    from .lammps import MAX_PROCESSES

    if engine != "lammps":
        raise _bad_input(f"processes={text!r} is only for --engine lammps: allowed with --engine lammps")
    try:
        v = float(text)
    except ValueError:
        v = math.nan
    if not (math.isfinite(v) and v == int(v) and 1 <= v <= MAX_PROCESSES):
        raise _bad_input(f"processes={text!r} is out of range: allowed integer 1 <= processes <= {MAX_PROCESSES}")
    return int(v)


def main(argv: list[str] | None = None) -> int:
    from .output import dumps

    argv = list(sys.argv[1:] if argv is None else argv)
    if warnings.showwarning is getattr(warnings, "_showwarning_orig", None):  # `python -m dem`: one line each
        warnings.showwarning = lambda message, *_a, **_k: print(f"dem: warning: {message}", file=sys.stderr)
    try:
        params, ns = parse(argv)
        if ns.keys:
            for k, doc in allowed_keys(ns.scene).items():
                print(f"{k:18s} {doc}")
            return 0
        import numpy as np

        from .runner import _set_threads
        from .scenes import build

        _set_threads(params.threads, params.particles)  # the system's first forces are summed at the run's thread count
        try:
            with np.errstate(over="raise", invalid="raise", divide="raise"):  # an error, not a warning line
                built = build(params)  # checks dt against t_DEM/50, the box size; the run takes this system
        except ArithmeticError as exc:  # in range one by one, but a derived value (kn from gammadot^2) overflows
            keys = ", ".join(sorted(ns.given)) or "the defaults"
            what = "divides by zero" if isinstance(exc, ZeroDivisionError) or "divide" in str(exc) else "overflows"
            raise ValueError(
                f"{keys}: allowed values whose derived quantities are finite numbers (one {what} the doubles)"
            ) from None
        if ns.engine == "lammps":
            from .lammps import _check_supported

            _check_supported(params)  # cooling and size distributions are refused before anything runs
            if ns.restart:
                raise ValueError(f"--restart={ns.restart!r} is only for --engine dem: allowed without --restart")
    except UsageError as exc:
        print(exc.line(), file=sys.stderr)
        return 2
    except ValueError as exc:
        print(f"dem: error: {exc}", file=sys.stderr)
        return 2
    from .output import CheckpointError
    from .runner import air_check, run

    out = ns.out or str(Path("runs") / "dem" / f"{params.scene}-{time.strftime('%Y%m%d-%H%M%S')}")
    found = Path(out) / "checkpoint.npz"
    resume = ns.engine == "dem" and ns.restart is None and found.is_file()  # a killed run: continue, not overwrite
    try:
        if ns.engine == "lammps":
            from .lammps import run as run_lammps

            res = run_lammps(params, out=out, processes=ns.processes, progress=not ns.quiet, built=built)
        else:
            if resume and not ns.quiet:
                print(
                    f"dem: continuing from {found} (the checkpoint of an earlier run into this --out)", file=sys.stderr
                )
            res = run(
                params,
                out=out,
                progress=not ns.quiet,
                restart=found if resume else ns.restart,
                checkpoint_wall_s=CHECKPOINT_WALL_S,
                built=built,
            )
    except RuntimeError as exc:  # LAMMPS itself failed: its first ERROR line
        print(f"dem: error: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        forget_interrupt_seen_in_exec()
        print(
            "dem: interrupted: rerunning the same command with the same --out continues from the last checkpoint",
            file=sys.stderr,
        )
        return 130
    except CheckpointError as exc:
        if resume:  # not this run's: refused rather than overwritten
            exc = CheckpointError(
                f"--out {out} holds the checkpoint of another run ({exc}); give another --out, "
                f"or remove {found} to start afresh"
            )
        print(f"dem: error: {exc}", file=sys.stderr)
        return 2
    except (ValueError, FileNotFoundError, KeyError) as exc:
        print(f"dem: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:  # a full or unwritable disk: a write() names no file, the output folder then
        print(f"dem: error: cannot write {exc.filename or out}: {exc.strerror or exc}", file=sys.stderr)
        return 1
    summ = res.summary()
    gas = air_check(res, params, ns.gas)
    if ns.json:
        print(dumps({**summ, **gas}))
    else:
        for k, v in summ.items():
            print(f"{k:22s} {v}")
        print(f"{'air':22s} {gas['gas_message']}")
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
