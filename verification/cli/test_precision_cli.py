#!/usr/bin/env python3
"""`sph run --precision float32|float64` through the program (issue 5, verification studies).

Usage: test_precision_cli.py PATH_TO_SPH REPO_ROOT
The CPU engine computes in float64 only, the GPU engine in float32 by default or float64 when
asked (app/main.cpp). Checked here, without a GPU:
  - `--engine cpu --precision float32`: exit status 2, a message naming the option and the
    allowed value, no output directory;
  - `--engine auto --precision float32` where auto falls back to the CPU engine: the same;
  - a value outside {float32, float64}: exit status 2 (CLI11's check);
  - `--engine cpu --precision float64`: runs; summary.json engine.precision is float64;
  - `--restart DIR --precision float32` for a float64 (CPU) checkpoint: exit status 2, the
    directory left INTERRUPTED; `--restart DIR --precision float64`: continues to the end.
With a usable GPU, also `--engine gpu` (float32) and `--engine gpu --precision float64`, whose
summary.json must say so (skipped where `--engine gpu` exits 3: no GPU; a failure instead when
SPH_REQUIRE_GPU=1).
Standard library only. Prints 'N passed, N failed' and exits nonzero on any failure.
"""
import os
import signal
import sys
import tempfile

from cli_checks import Program, check, finish, gpu_required, summary, wait_for_checkpoint_after

sph, root = sys.argv[1], sys.argv[2]
program = Program(sph)
run = program.run
TINY = os.path.join(root, "data/scenes/tiny/footpad-impact.yaml")


def refused_as_cpu_float32(r, out, what):
    check(r.returncode == 2, f"{what}: exit status 2, got {r.returncode}: {r.stderr[-400:]}")
    check("--precision float32" in r.stderr and "--precision float64" in r.stderr and
          "float64 only" in r.stderr, f"{what}: the message names the option and the allowed value: "
          + r.stderr[-400:])
    check(not os.path.exists(out), f"{what}: no output directory written")


with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "cpu-float32")
    r = run("run", TINY, "-o", out, "--engine", "cpu", "--precision", "float32", "-q")
    refused_as_cpu_float32(r, out, "--engine cpu --precision float32")

    out = os.path.join(tmp, "bad-value")
    r = run("run", TINY, "-o", out, "--engine", "cpu", "--precision", "float16", "-q")
    check(r.returncode == 2, f"--precision float16: exit status 2, got {r.returncode}: {r.stderr[-300:]}")
    check("--precision" in r.stderr and "float16" in r.stderr, "--precision float16: the message names it: " +
          r.stderr[-300:])
    check(not os.path.exists(out), "--precision float16: no output directory written")

    out = os.path.join(tmp, "cpu-float64")
    r = run("run", TINY, "-o", out, "--engine", "cpu", "--precision", "float64", "-q")
    if check(r.returncode == 0, "--engine cpu --precision float64 runs: " + r.stderr[-500:]):
        engine = summary(out)["engine"]
        check(engine["name"] == "cpu-reference" and engine["precision"] == "float64",
              f"--engine cpu --precision float64: summary.json engine {engine}")
        check("--precision float64" in engine["selection"], "the selection note records --precision: " +
              engine["selection"])

    # The GPU engine, where there is one; else `auto` falls back to the CPU and float32 is refused.
    gpu64 = os.path.join(tmp, "gpu-float64")
    r = run("run", TINY, "-o", gpu64, "--engine", "gpu", "--precision", "float64", "-q")
    if r.returncode == 3:
        check(not gpu_required(), "SPH_REQUIRE_GPU=1 but --engine gpu found no usable GPU: " + r.stderr[-400:])
        print("no usable GPU: the GPU precision runs are skipped; --engine auto is the CPU engine here")
        out = os.path.join(tmp, "auto-float32")
        r = run("run", TINY, "-o", out, "--engine", "auto", "--precision", "float32", "-q")
        refused_as_cpu_float32(r, out, "--engine auto (CPU) --precision float32")
        check("--engine auto chose the CPU" in r.stderr, "the message says auto chose the CPU: " + r.stderr[-400:])
    else:
        if check(r.returncode == 0, "--engine gpu --precision float64 runs: " + r.stderr[-500:]):
            check(summary(gpu64)["engine"]["precision"] == "float64", "GPU float64: summary.json says float64")
        gpu32 = os.path.join(tmp, "gpu-default")
        r = run("run", TINY, "-o", gpu32, "--engine", "gpu", "-q")
        if check(r.returncode == 0, "--engine gpu runs: " + r.stderr[-500:]):
            check(summary(gpu32)["engine"]["precision"] == "float32", "GPU default: summary.json says float32")

    # A restart continues in the checkpoint's precision: another one is refused.
    with open(TINY) as f:
        text = f.read()
    scene = os.path.join(tmp, "checkpointed.yaml")
    with open(scene, "w") as f:
        f.write(text.rstrip() + "\n  checkpoint_every_steps: 4\n")
    d = os.path.join(tmp, "interrupted")
    proc = program.start("run", scene, "-o", d, "--engine", "cpu", "-q")
    wait_for_checkpoint_after(d, proc, -1)
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=300)
    if check(proc.returncode == 4 and os.path.exists(os.path.join(d, "INTERRUPTED")),
             f"SIGINT after the first checkpoint: exit status 4 and INTERRUPTED, got {proc.returncode}: {err[-300:]}"):
        r = run("run", "--restart", d, "--precision", "float32", "-q")
        check(r.returncode == 2, f"restart with --precision float32 of a float64 checkpoint: exit status 2, got "
              f"{r.returncode}: {r.stderr[-400:]}")
        check("--precision float32" in r.stderr and "float64" in r.stderr and "leave out --precision" in r.stderr,
              "the refusal names the option and the checkpoint's precision: " + r.stderr[-400:])
        check(os.path.exists(os.path.join(d, "INTERRUPTED")) and not os.path.exists(os.path.join(d, "RUNNING")),
              "a refused restart leaves the directory INTERRUPTED")
        r = run("run", "--restart", d, "--precision", "float64", "-q")
        if check(r.returncode == 0, "restart with the checkpoint's precision (float64) continues: " +
                 r.stderr[-500:]):
            check(summary(d)["engine"]["precision"] == "float64", "the continued run's summary says float64")

finish()
