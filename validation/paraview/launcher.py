"""Running a module of this package under pvpython from Debian's /usr/bin/python3 (the report,
the tests), headless: `pvpython -m validation.paraview.MODULE` with the repository root on
PYTHONPATH (verification.common.modules), from any working directory.

pvpython is the one on PATH, or the file the environment variable SPH_PVPYTHON names. Debian's
ParaView 5.11 renders only through an X server (pvbatch --force-offscreen-rendering and
pvpython without DISPLAY abort: "bad X server connection"), so a script that renders runs
under `xvfb-run -a` (a private X server on a free display number) when xvfb-run is installed,
else directly on the DISPLAY the environment gives. A script that only reads data needs no
X server (display=False). find_launcher raises ParaViewMissing with the reason and the Debian
packages to install when what is needed is not there.
"""

import dataclasses
import os
import random
import shutil
import signal
import subprocess

from verification.common import modules

PVPYTHON_VARIABLE = "SPH_PVPYTHON"
INSTALL_HINT = ("Debian: paraview python3-paraview xvfb, e.g. "
                "scripts/install-deps.sh --with-paraview")
XVFB_SCREEN = "-screen 0 1920x1080x24 -noreset"
X_FAILURE = "bad X server connection"
X_RETRIES = 2


class ParaViewMissing(RuntimeError):
    """pvpython, or the X server a render needs, is not there; str() says which."""


@dataclasses.dataclass
class Launcher:
    pvpython: str
    xvfb_run: str = None     # None: pvpython runs directly

    def command(self, module, args=(), server_num=None):
        """The command line running `pvpython -m module args` (under xvfb-run, looking for a
        free X display from server_num up)."""
        line = modules.command(module, args, python=self.pvpython)
        if self.xvfb_run:
            start = ["-n", str(server_num)] if server_num is not None else []
            line = [self.xvfb_run, "-a", *start, "-s", XVFB_SCREEN] + line
        return line

    def run(self, module, args=(), timeout=600, extra_env=None):
        """subprocess.CompletedProcess of the module (text output captured), with the
        repository root on PYTHONPATH (and extra_env); subprocess.TimeoutExpired past timeout
        seconds (None: no limit).

        Under xvfb-run: two `xvfb-run -a` started at once can take the same display (each
        sees it free; one X server then fails and its pvpython aborts with "bad X server
        connection"), so the search starts at a number drawn for this call and such a run is
        tried again (X_RETRIES times) from another. The X server runs with -noreset: by
        default Xvfb resets when its last client disconnects, and ParaView, which connects
        twice, then failed about one start in two on a loaded machine with the same message.
        Each attempt is its own process group, ended whole afterwards: an xvfb-run that stops
        before its clean-up (killed at the timeout, or failing to remove its temporary folder)
        would otherwise leave its Xvfb running."""
        draw = random.Random()
        for _ in range(X_RETRIES + 1):
            server = draw.randrange(100, 30000) if self.xvfb_run else None
            proc = _run_group(self.command(module, args, server), timeout,
                              dict(modules.environ_with_root(), **(extra_env or {})))
            if not (self.xvfb_run and proc.returncode != 0 and
                    X_FAILURE in (proc.stdout or "") + (proc.stderr or "")):
                break
        return proc


def _run_group(line, timeout, env):
    """subprocess.run(line) in a new process group (session), whatever is left of the group
    ended (SIGTERM) when it returns or times out."""
    child = subprocess.Popen(line, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             env=env, start_new_session=True)
    try:
        out, err = child.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        _end_group(child.pid)
        child.communicate()
        raise
    finally:
        _end_group(child.pid)
    return subprocess.CompletedProcess(line, child.returncode, out, err)


def _end_group(pgid):
    try:
        os.killpg(pgid, signal.SIGTERM)
    except (ProcessLookupError, PermissionError):
        pass


def find_launcher(display=True, environ=None):
    """A Launcher for scripts that render (display=True) or only read; raises ParaViewMissing."""
    environ = os.environ if environ is None else environ
    path = environ.get("PATH", os.defpath)
    named = environ.get(PVPYTHON_VARIABLE)
    if named:
        if not (os.path.isfile(named) and os.access(named, os.X_OK)):
            raise ParaViewMissing(f"{PVPYTHON_VARIABLE}={named} is not an executable file")
        pvpython = named
    else:
        pvpython = shutil.which("pvpython", path=path)
        if not pvpython:
            raise ParaViewMissing(f"pvpython not found on PATH (set {PVPYTHON_VARIABLE}, or "
                                  f"install it: {INSTALL_HINT})")
    if not display:
        return Launcher(pvpython)
    xvfb_run = shutil.which("xvfb-run", path=path)
    if xvfb_run:
        return Launcher(pvpython, xvfb_run)
    if environ.get("DISPLAY"):
        return Launcher(pvpython)
    raise ParaViewMissing("ParaView renders need an X server: xvfb-run not found and DISPLAY "
                          f"not set ({INSTALL_HINT})")
