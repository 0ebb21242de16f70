"""Running one of the tools in another process: `python -m MODULE ARGS` with the repository
root (the import root of validation and verification) first on PYTHONPATH, so that the child
finds the package from any working directory, whatever the parent was started with."""

import os
import sys

from . import REPO_ROOT


def environ_with_root(environ=None):
    """A copy of environ (default os.environ) with REPO_ROOT first on PYTHONPATH."""
    env = dict(os.environ if environ is None else environ)
    parts = [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p and p != REPO_ROOT]
    env["PYTHONPATH"] = os.pathsep.join([REPO_ROOT] + parts)
    return env


def command(module, args=(), python=None, options=()):
    """[python (default this interpreter), *options, '-m', module, *args]."""
    return [python or sys.executable, *options, "-m", module, *[str(a) for a in args]]
