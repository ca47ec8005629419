"""`python3 -m pydriver ...` from a fresh checkout: runs the (idempotent) setup, then re-runs itself in the venv.

Standard library only until the hand-over, so that the system Python can start it.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

VENV = Path(__file__).resolve().parent.parent / ".venv"


def _in_project_venv() -> bool:
    return Path(sys.prefix).resolve() == VENV.resolve()


def bootstrap(argv: list[str]) -> int:
    if not _in_project_venv():
        from pydriver import setup_env

        if argv[:1] == ["--version"]:
            from pydriver import __version__

            print(f"pydriver {__version__}")
            return 0
        rc = setup_env.main(argv[1:] if argv[:1] == ["setup"] else [])
        if rc != 0 or argv[:1] == ["setup"]:
            return rc
        python = VENV / "bin" / "python"
        os.execv(python, [str(python), "-m", "pydriver", *argv])
    from pydriver.cli import main

    return main(argv)


if __name__ == "__main__":
    sys.exit(bootstrap(sys.argv[1:]))
