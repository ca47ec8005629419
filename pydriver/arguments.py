"""Command-line parsing shared by every pydriver command and the DEM's: one-line errors, exit code 2.

Standard library only, imported by the CLI layers of both packages (pydriver.cli, pydriver.foam.command,
dem.cli), so it sits at the bottom of the import graph beside pydriver.atomic.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable
from typing import NoReturn

# The exit codes of every command (pydriver and dem alike; the README's table):
EXIT_FAILED = 1  # a run, or a case of a sweep, failed; the disk is full or read-only
EXIT_BAD_INPUT = 2  # refused before anything ran: bad input, or an output folder another sweep holds
EXIT_NO_STEADY_STATE = 3  # the physics has no steady state (MKT's thermal runaway, elastic heating)
EXIT_INTERRUPTED = 130  # Ctrl-C (SIGINT), as a shell reports it: what was complete is kept and resumes


def forget_interrupt_seen_in_exec() -> None:
    """CPython (3.11 here) marks a KeyboardInterrupt that passed through exec() or eval() of a string (a
    dataclass or namedtuple being made during a lazy import) as unhandled, and `python -m` then ends the
    process by SIGINT (exit -2) though we caught it: 1 Ctrl-C in 8 did, in the first second of a stability
    run. Executing a string resets that mark, so the exit code stays 130 (EXIT_INTERRUPTED)."""
    exec("pass")  # a constant string: it resets the interpreter's mark, nothing else


class UsageError(ValueError):
    """Bad command-line input; `prog: error: message` is the one line the user sees."""

    def __init__(self, message: str, prog: str) -> None:
        super().__init__(message)
        self.prog = prog

    def line(self) -> str:
        return f"{self.prog}: error: {self}"


class OneLineParser(argparse.ArgumentParser):
    """argparse whose errors raise UsageError (one line, no usage dump) instead of exiting mid-parse."""

    def error(self, message: str) -> NoReturn:
        raise UsageError(message, self.prog)

    def _get_values(self, action: argparse.Action, arg_strings: list[str]) -> object:
        # Python 3.11's argparse turns `--key=--` into [] without calling the type: a missing value
        if action.option_strings and arg_strings == ["--"]:
            self.error(f"argument {'/'.join(action.option_strings)}: expected one argument")
        return super()._get_values(action, arg_strings)


def number(name: str, low: float, high: float, low_open: bool = True, high_open: bool = True) -> Callable[[str], float]:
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
            # the value as typed: `:g` would show 1.0000001 as 1, inside the range it breaks
            raise argparse.ArgumentTypeError(f"{name} = {text.strip()} is out of range: allowed {allowed}")
        return value

    return parse


def add_set_option(parser: argparse.ArgumentParser, help: str) -> None:
    """`--set KEY=VALUE ...` (repeatable, collected into `sets`): the one spelling every command takes."""
    parser.add_argument("--set", dest="sets", action="extend", nargs="+", default=[], metavar="KEY=VALUE", help=help)
