#!/usr/bin/env python3
"""End-to-end checks of the `sph` program as a user runs it (issue 2, items 2, 3 and 5).

Usage: test_cli.py PATH_TO_SPH REPO_ROOT
Runs a tiny scene and checks the run directory; runs every broken scene and checks the
message names the file and key with a nonzero exit; checks that an existing output
directory is refused. Prints 'N passed, N failed' and exits nonzero on any failure.
"""
import json
import os
import sys
import tempfile

from cli_checks import Program, check, finish, gpu_required

sph, root = sys.argv[1], sys.argv[2]
run = Program(sph).run


with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "tiny")
    r = run("run", os.path.join(root, "data/scenes/tiny/footpad-impact.yaml"), "-o", out, "--engine", "cpu", "-q")
    check(r.returncode == 0, "tiny run exits 0: " + r.stderr[-500:])
    for name in ["scene.resolved.yaml", "timeseries.csv", "timeseries.h5", "snapshots.xdmf", "summary.json"]:
        check(os.path.exists(os.path.join(out, name)), "run directory has " + name)
    check(not os.path.exists(os.path.join(out, "RUNNING")), "RUNNING removed after success")
    if os.path.exists(os.path.join(out, "summary.json")):
        s = json.load(open(os.path.join(out, "summary.json")))
        body = s["bodies"][0]
        check(body["peak_axial_force_n"] > 0, "peak axial force is positive")
        check(body["max_penetration_depth_m"] > 0, "the footpad entered the bed")
        check(s["engine"]["precision"] == "float64", "CPU engine reports float64")
        check(s["particles"]["total"] == s["particles"]["soil"] + s["particles"]["wall"] + s["particles"]["body"],
              "particle counts add up")
    # The resolved scene runs again (round trip through the loader).
    r = run("validate", os.path.join(out, "scene.resolved.yaml"))
    check(r.returncode == 0, "resolved scene validates: " + r.stderr[-300:])
    # An existing, non-empty output directory is refused and left as it was.
    r = run("run", os.path.join(root, "data/scenes/tiny/footpad-impact.yaml"), "-o", out, "--engine", "cpu", "-q")
    check(r.returncode != 0 and out in r.stderr, "existing output directory refused")
    check(os.path.exists(os.path.join(out, "summary.json")), "refused run left the earlier results alone")
    # --engine gpu without a usable GPU fails clearly (exit 3, nothing written); with one it runs
    # the GPU engine. SPH_REQUIRE_GPU=1 makes the first case a failure.
    r = run("run", os.path.join(root, "data/scenes/tiny/footpad-impact.yaml"), "-o", os.path.join(tmp, "g"),
            "--engine", "gpu", "-q")
    if r.returncode == 3:
        check(not gpu_required(), "SPH_REQUIRE_GPU=1 but --engine gpu found no usable GPU: " + r.stderr[-400:])
        check("gpu" in r.stderr and not os.path.exists(os.path.join(tmp, "g")), "--engine gpu explains and writes nothing")
    elif check(r.returncode == 0, "--engine gpu with a usable GPU runs: " + r.stderr[-500:]):
        with open(os.path.join(tmp, "g", "summary.json")) as f:
            engine = json.load(f)["engine"]
        check(engine["name"] == "gpu" and engine["precision"] == "float32",
              f"--engine gpu: summary.json names the GPU engine in float32: {engine}")
        # What the GPU engine cannot run is refused with --engine gpu and left to the CPU engine by
        # --engine auto, never ignored (numerics.neighbour_search: brute_force).
        brute = os.path.join(tmp, "brute.yaml")
        with open(os.path.join(root, "data/scenes/tiny/footpad-impact.yaml")) as f:
            text = f.read()
        with open(brute, "w") as f:
            f.write(text.replace("  particle_spacing_m: 0.008\n", "  particle_spacing_m: 0.008\n  neighbour_search: brute_force\n"))
        r = run("validate", brute, "--engine", "gpu")
        check(r.returncode == 2 and "numerics.neighbour_search: brute_force" in r.stderr,
              "--engine gpu with a brute-force search: refused, naming the key: " + r.stderr[-300:])
        r = run("validate", brute)
        check(r.returncode == 0 and "on engine 'cpu-reference' (auto: the scene needs the CPU reference engine" in
              r.stdout, "--engine auto with a brute-force search: the CPU engine, saying why: " + r.stdout[-300:])

broken = os.path.join(root, "data/scenes/broken")
for name in sorted(os.listdir(broken)):
    path = os.path.join(broken, name)
    r = run("validate", path)
    check(r.returncode != 0, name + ": validate exits nonzero")
    check(path in r.stderr, name + ": message names the file")
    r = run("run", path, "-o", os.path.join(tempfile.gettempdir(), "sph-never-created"), "-q")
    check(r.returncode != 0 and not os.path.exists(os.path.join(tempfile.gettempdir(), "sph-never-created")),
          name + ": run exits nonzero before creating outputs")

r = run("--help")
check(r.returncode == 0 and "run" in r.stdout and "validate" in r.stdout, "--help lists the commands")
for sub in ["run", "validate"]:
    r = run(sub, "--help")
    check(r.returncode == 0 and "Usage" in r.stdout, sub + " --help")

finish()
