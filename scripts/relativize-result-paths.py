#!/usr/bin/env python3
"""Rewrites the absolute paths in results files written before the tools recorded relative
ones: verification/common/relativize_paths.py (its docstring has the usage), run by this path.
"""
if __name__ == "__main__" and not __package__:
    # Run by its path: run as the module named below, with the repository root (the import
    # root of the tools, pyproject.toml) on PYTHONPATH: same interpreter, options and process.
    import os
    import sys
    _root = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
    _path = os.environ.get("PYTHONPATH")
    os.environ["PYTHONPATH"] = _root + (os.pathsep + _path if _path else "")
    _python = sys.orig_argv[:len(sys.orig_argv) - len(sys.argv)]
    os.execvp(_python[0], _python + ["-m", "verification.common.relativize_paths"] + sys.argv[1:])

