"""What the CLI tests (test_cli.py, test_restart_cli.py, test_precision_cli.py) share: the tally
of checks, running the program under test, and reading a run directory's summary and
checkpoints. Standard library only; each test script runs with this folder on sys.path."""
import json
import os
import subprocess
import sys
import time

_tally = {"passed": 0, "failed": 0}


def check(condition, what):
    """Counts one check; prints `FAIL: what` when it fails. Returns the condition."""
    if condition:
        _tally["passed"] += 1
    else:
        _tally["failed"] += 1
        print("FAIL:", what)
    return condition


def gpu_required():
    """True when the environment demands a GPU (SPH_REQUIRE_GPU=1, as scripts/gpu-check.sh sets):
    a GPU part of a test that finds no usable GPU then fails instead of skipping, as the C++ GPU
    tests do (verification/support/require_gpu.hpp)."""
    return os.environ.get("SPH_REQUIRE_GPU") == "1"


def finish():
    """Prints 'N passed, N failed' and exits, nonzero on any failure."""
    print(f"{_tally['passed']} passed, {_tally['failed']} failed")
    sys.exit(1 if _tally["failed"] else 0)


class Program:
    """The sph executable under test."""

    def __init__(self, path):
        self.path = path

    def run(self, *args, timeout=600):
        """Runs it to the end; the CompletedProcess (text stdout and stderr)."""
        return subprocess.run([self.path, *args], capture_output=True, text=True, timeout=timeout)

    def start(self, *args):
        """Starts it; the Popen (text stdout and stderr pipes)."""
        return subprocess.Popen([self.path, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                text=True)


def summary(run_dir):
    with open(os.path.join(run_dir, "summary.json")) as f:
        return json.load(f)


def checkpoint_steps(run_dir):
    """The steps of the run's checkpoints (checkpoints/checkpoint_<step>.h5), sorted."""
    try:
        names = os.listdir(os.path.join(run_dir, "checkpoints"))
    except OSError:
        return []
    return sorted(int(n[len("checkpoint_"):-3]) for n in names if n.startswith("checkpoint_") and n.endswith(".h5"))


def wait_for_checkpoint_after(run_dir, proc, step, timeout=120):
    """Waits until a checkpoint beyond `step` exists; False if the run ended first."""
    end = time.time() + timeout
    while time.time() < end:
        if any(s > step for s in checkpoint_steps(run_dir)):
            return True
        if proc.poll() is not None:
            return False
        time.sleep(0.02)
    return False
