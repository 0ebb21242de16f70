#!/usr/bin/env python3
"""Checkpoints, restarts and the watchdog through the program (issue 5, parts 3 and 4).

Usage: test_restart_cli.py PATH_TO_SPH REPO_ROOT
Runs a tiny impact with a checkpoint every 4 steps:
  - uninterrupted, as the reference;
  - killed with SIGKILL at random moments after its first periodic checkpoint (and its
    restarts killed again at random), then `sph run --restart DIR` until it completes: the
    summary's headline numbers, the time series (no duplicate or missing row) and the snapshot
    index must equal the reference's bit for bit (CPU engine);
  - stopped with SIGINT and with SIGTERM: exit status 4, INTERRUPTED, a checkpoint, no
    summary.json; then continued to the same results;
  - restarts that must be refused (exit status 2, with a message saying why): a completed run,
    a failed one, one still running, one without checkpoint, a scene that does not match,
    -o with --restart, --engine gpu for a CPU checkpoint, a missing directory;
  - the watchdog: a runaway bound below the impact's soil speed stops the run at the first
    step above it: exit status 5, FAILED naming the step, the particle and its position and the
    last good checkpoint, no summary.json.
Standard library only. SPH_TEST_SEED=N repeats a sequence of kill moments. Prints
'N passed, N failed' and exits nonzero on any failure.
"""
import csv
import json
import os
import random
import shutil
import signal
import sys
import tempfile
import time

from cli_checks import Program, check, checkpoint_steps, finish, wait_for_checkpoint_after

sph, root = sys.argv[1], sys.argv[2]
program = Program(sph)
run, start = program.run, program.start
seed = int(os.environ.get("SPH_TEST_SEED", str(random.randrange(1 << 30))))
rng = random.Random(seed)
print("kill moments from seed", seed, "(SPH_TEST_SEED to repeat)")


def series(run_dir):
    with open(os.path.join(run_dir, "timeseries.csv")) as f:
        rows = list(csv.reader(line for line in f if not line.startswith("#")))
    return rows[0], rows[1:]


def read(path):
    with open(path) as f:
        return f.read()


def same_results(run_dir, reference, what):
    """The continued run's outputs against the uninterrupted one's."""
    if not check(os.path.exists(os.path.join(run_dir, "summary.json")), what + ": summary.json written"):
        return
    got = json.load(open(os.path.join(run_dir, "summary.json")))
    want = json.load(open(os.path.join(reference, "summary.json")))
    for b_got, b_want in zip(got["bodies"], want["bodies"]):
        for key in ["peak_axial_force_n", "peak_axial_force_time_s", "max_penetration_depth_m",
                    "max_penetration_depth_time_s", "final_penetration_depth_m", "final_velocity_z_m_s"]:
            check(b_got[key] == b_want[key], f"{what}: {key} {b_got[key]!r} == {b_want[key]!r} (bit for bit)")
    check(got["energy"] == want["energy"], what + ": energy-balance error bit for bit")
    check(got["steps"] == want["steps"], what + ": steps and dt range")
    check(got["restarts"]["count"] >= 1, what + ": summary counts the restarts")
    header, rows = series(run_dir)
    steps = [int(float(r[header.index("step")])) for r in rows]
    check(len(steps) == len(set(steps)), what + ": no duplicate time-series row")
    check(steps == sorted(steps), what + ": time-series rows in step order")
    _, want_rows = series(reference)
    check(steps == [int(float(r[header.index("step")])) for r in want_rows], what + ": no missing time-series row")
    check(read(os.path.join(run_dir, "timeseries.csv")) == read(os.path.join(reference, "timeseries.csv")),
          what + ": timeseries.csv identical to the uninterrupted run's")
    check(read(os.path.join(run_dir, "snapshots.xdmf")) == read(os.path.join(reference, "snapshots.xdmf")),
          what + ": snapshots.xdmf identical (same snapshots at the same steps and times)")
    check(sorted(os.listdir(os.path.join(run_dir, "snapshots"))) ==
          sorted(os.listdir(os.path.join(reference, "snapshots"))), what + ": the same snapshot files")
    for marker in ["RUNNING", "INTERRUPTED", "FAILED", "checkpoints"]:
        check(not os.path.exists(os.path.join(run_dir, marker)), what + ": no " + marker + " after completion")


with tempfile.TemporaryDirectory() as tmp:
    tiny = read(os.path.join(root, "data/scenes/tiny/footpad-impact.yaml"))
    assert "  snapshot_every_steps: 0\n" in tiny and tiny.rstrip().endswith("snapshot_every_steps: 0")
    scene_text = tiny.replace("  snapshot_every_steps: 0\n", "  snapshot_every_steps: 20\n") + \
        "  checkpoint_every_steps: 4\n"
    scene = os.path.join(tmp, "scene.yaml")
    with open(scene, "w") as f:
        f.write(scene_text)

    reference = os.path.join(tmp, "reference")
    r = run("run", scene, "-o", reference, "--engine", "cpu", "-q")
    check(r.returncode == 0, "uninterrupted run exits 0: " + r.stderr[-500:])
    check(not os.path.exists(os.path.join(reference, "checkpoints")), "a completed run keeps no checkpoints")
    total_steps = json.load(open(os.path.join(reference, "summary.json")))["steps"]["total"]

    # ---- SIGKILL at random moments, restarts killed again, until the run completes.
    for trial in range(3):
        d = os.path.join(tmp, f"killed{trial}")
        proc = start("run", scene, "-o", d, "--engine", "cpu", "-q")
        kills = 0
        while True:
            if not wait_for_checkpoint_after(d, proc, max([0] + checkpoint_steps(d)) if kills else 0):
                proc.wait()
                break
            time.sleep(rng.uniform(0.0, 1.5))
            if proc.poll() is not None:
                break
            proc.send_signal(signal.SIGKILL)
            proc.wait()
            kills += 1
            check(os.path.exists(os.path.join(d, "RUNNING")), f"trial {trial}: a killed run leaves RUNNING")
            check(not os.path.exists(os.path.join(d, "summary.json")), f"trial {trial}: a killed run has no summary")
            if kills >= 3 or rng.random() < 0.4:
                r = run("run", "--restart", d, "-q")
                check(r.returncode == 0, f"trial {trial}: restart after {kills} kills exits 0: " + r.stderr[-800:])
                break
            proc = start("run", "--restart", d, "-q")
        print(f"trial {trial}: {kills} kills")
        if kills == 0:
            print(f"trial {trial}: the run ended before a kill; nothing restarted")
            continue
        same_results(d, reference, f"killed {kills} times (trial {trial})")

    # ---- SIGINT and SIGTERM: a checkpoint, a clean exit with status 4, INTERRUPTED.
    interrupted = {}
    for sig in [signal.SIGINT, signal.SIGTERM]:
        name = signal.Signals(sig).name
        d = os.path.join(tmp, name.lower())
        proc = start("run", scene, "-o", d, "--engine", "cpu", "-q")
        if not check(wait_for_checkpoint_after(d, proc, 0), name + ": a periodic checkpoint before the signal"):
            proc.wait()
            continue
        time.sleep(rng.uniform(0.0, 0.5))
        proc.send_signal(sig)
        out, err = proc.communicate(timeout=300)
        check(proc.returncode == 4, f"{name}: exit status 4, got {proc.returncode}: {err[-500:]}")
        check("--restart" in err and "INTERRUPTED" in err, name + ": the message says how to continue: " + err[-300:])
        check(os.path.exists(os.path.join(d, "INTERRUPTED")), name + ": INTERRUPTED written")
        check(name in read(os.path.join(d, "INTERRUPTED")), name + ": INTERRUPTED names the signal")
        check(not os.path.exists(os.path.join(d, "RUNNING")), name + ": RUNNING removed")
        check(not os.path.exists(os.path.join(d, "summary.json")), name + ": no summary.json")
        check(os.path.exists(os.path.join(d, "timeseries.csv")), name + ": the time series keeps its name")
        steps = checkpoint_steps(d)
        check(len(steps) >= 1 and len(steps) <= 2, name + f": at most 2 checkpoints kept: {steps}")
        header, rows = series(d)
        if steps:
            check(int(float(rows[-1][header.index("step")])) <= steps[-1],
                  name + ": no time-series row after the last checkpoint")
        interrupted[name] = d

    if "SIGINT" in interrupted:
        d = interrupted["SIGINT"]
        # Copies for the refusals, before the original is continued.
        no_checkpoint, edited, other_scene = (os.path.join(tmp, n) for n in ["no-ckpt", "edited", "other"])
        for copy in [no_checkpoint, edited, other_scene]:
            shutil.copytree(d, copy)
        shutil.rmtree(os.path.join(no_checkpoint, "checkpoints"))
        r = run("run", "--restart", no_checkpoint, "-q")
        check(r.returncode == 2 and "no checkpoint" in r.stderr, "no checkpoint: refused: " + r.stderr[-300:])
        resolved = os.path.join(edited, "scene.resolved.yaml")
        text = read(resolved)
        check("cfl_number: 0.2" in text, "the resolved scene holds cfl_number: 0.2")
        with open(resolved, "w") as f:
            f.write(text.replace("cfl_number: 0.2", "cfl_number: 0.3"))
        r = run("run", "--restart", edited, "-q")
        check(r.returncode == 2 and "is not the one" in r.stderr and "cfl_number" in r.stderr,
              "an edited scene.resolved.yaml: refused, naming the line: " + r.stderr[-400:])
        check(os.path.exists(os.path.join(edited, "INTERRUPTED")) and not os.path.exists(os.path.join(edited, "RUNNING")),
              "a refused restart leaves the directory as it was")
        wrong = os.path.join(tmp, "wrong.yaml")
        with open(wrong, "w") as f:
            f.write(scene_text.replace("mass_kg: 1.5", "mass_kg: 1.6"))
        r = run("run", wrong, "--restart", other_scene, "-q")
        check(r.returncode == 2 and "is not the one" in r.stderr and wrong in r.stderr,
              "another scene file: refused: " + r.stderr[-400:])
        r = run("run", "--restart", d, "-o", os.path.join(tmp, "x"), "-q")
        check(r.returncode == 2 and "-o" in r.stderr, "-o with --restart: refused: " + r.stderr[-300:])
        r = run("run", "--restart", d, "--engine", "gpu", "-q")
        check(r.returncode == 2 and "cpu-reference" in r.stderr, "--engine gpu for a CPU checkpoint: refused: " +
              r.stderr[-300:])
        # The run's own scene file may be given; then it continues.
        r = run("run", scene, "--restart", d, "-q")
        check(r.returncode == 0, "SIGINT: continued with its scene file: " + r.stderr[-800:])
        same_results(d, reference, "SIGINT")
    if "SIGTERM" in interrupted:
        r = run("run", "--restart", interrupted["SIGTERM"], "-q")
        check(r.returncode == 0, "SIGTERM: continued: " + r.stderr[-800:])
        same_results(interrupted["SIGTERM"], reference, "SIGTERM")

    r = run("run", "--restart", reference, "-q")
    check(r.returncode == 2 and "completed" in r.stderr, "a completed run: refused: " + r.stderr[-300:])
    r = run("run", "--restart", os.path.join(tmp, "nowhere"), "-q")
    check(r.returncode == 2 and "no such run directory" in r.stderr, "a missing directory: refused: " + r.stderr[-300:])

    # A run still going is refused (its lock is held), and is not disturbed.
    live = os.path.join(tmp, "live")
    proc = start("run", scene, "-o", live, "--engine", "cpu", "-q")
    if check(wait_for_checkpoint_after(live, proc, 0), "live run: a checkpoint"):
        r = run("run", "--restart", live, "-q")
        check(r.returncode == 2 and "still going" in r.stderr, "a live run: refused: " + r.stderr[-300:])
        check(proc.poll() is None, "the live run goes on")
    proc.send_signal(signal.SIGKILL)
    proc.wait()

    # ---- The watchdog: a runaway bound below the soil's speed in this impact (about 4.4 m/s).
    unstable_scene = os.path.join(tmp, "unstable.yaml")
    with open(unstable_scene, "w") as f:
        f.write(scene_text + "  runaway_speed_m_s: 4.2\n")
    u = os.path.join(tmp, "unstable")
    r = run("run", unstable_scene, "-o", u, "--engine", "cpu", "-q")
    check(r.returncode == 5, f"watchdog: exit status 5, got {r.returncode}: " + r.stderr[-500:])
    failed_text = read(os.path.join(u, "FAILED")) if os.path.exists(os.path.join(u, "FAILED")) else ""
    for part in ["unstable at step ", "soil particle ", "(generation id) at (", "runaway bound 4.2 m/s",
                 "Last good state: the checkpoint checkpoints/checkpoint_"]:
        check(part in failed_text, "watchdog: FAILED says '" + part + "': " + failed_text[:400])
        check(part in r.stderr, "watchdog: the message says '" + part + "'")
    check(not os.path.exists(os.path.join(u, "summary.json")), "watchdog: no summary.json")
    check(os.path.exists(os.path.join(u, "timeseries.csv.incomplete")), "watchdog: results marked .incomplete")
    check(len(checkpoint_steps(u)) >= 1, "watchdog: the last good checkpoint is kept")
    r = run("run", "--restart", u, "-q")
    check(r.returncode == 2 and "failed" in r.stderr, "a failed run: refused: " + r.stderr[-300:])

finish()
