#!/usr/bin/env python3
"""Faults that used to lose or misreport data (issue 14), through the program as a user meets them.

Usage: test_faults_cli.py PATH_TO_SPH REPO_ROOT
  - a full disk: a tmpfs (CI runs as root; without mount rights a per-file size limit,
    RLIMIT_FSIZE, stands in for the step-0 case) that fills at the step-0 checkpoint and at a
    later one: exit 1, FAILED with the reason, no crash; the later one continued with --restart
    once there is room, to the uninterrupted run's numbers;
  - an orphaned run: its folder removed and a new run started at the same path: the orphan
    stops and writes nothing into the new run;
  - a live reader: h5py reads timeseries.h5 while the run writes it, and holds it open through
    a restart; a refused restart leaves every file byte for byte as it was;
  - a damaged checkpoint (one flipped byte): the restart warns, falls back to the one before and
    ends with the uninterrupted run's numbers;
  - stop reasons: end_time (exactly), max_steps; the printed result names them;
  - input: /dev/zero, a file larger than the cap, --threads beyond what the machine can start
    under a memory limit, a scene too large for memory (validate and run say the same), a scene
    name too long for a folder;
  - small things: --version, an unknown command, -o "", two runs of one scene in one second,
    a run piped into head.
Standard library only, plus h5py for the reader (/usr/bin/python3 has it; skipped loudly if not).
Prints 'N passed, N failed' and exits nonzero on any failure.
"""
import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time

from cli_checks import Program, check, checkpoint_steps, finish, wait_for_checkpoint_after

sph, root = sys.argv[1], sys.argv[2]
program = Program(sph)
run, start = program.run, program.start


def read(path, mode="r"):
    with open(path, mode) as f:
        return f.read()


def write(path, text):
    with open(path, "w") as f:
        f.write(text)


def summary_numbers(run_dir):
    s = json.load(open(os.path.join(run_dir, "summary.json")))
    b = s["bodies"][0]
    return (b["peak_axial_force_n"], b["peak_axial_force_time_s"], b["max_penetration_depth_m"],
            b["final_penetration_depth_m"], s["steps"]["total"], s["time"]["end_time_s"])


def snapshot_of_files(d):
    """Every file under d with its bytes (what 'left as it was' compares)."""
    out = {}
    for base, _, files in os.walk(d):
        for name in files:
            p = os.path.join(base, name)
            out[os.path.relpath(p, d)] = read(p, "rb")
    return out


class Tmpfs:
    """A tmpfs of `size` at `path` (root with mount rights), else None from mount()."""

    def __init__(self, path, size):
        self.path, self.size, self.mounted = path, size, False

    def mount(self):
        os.makedirs(self.path, exist_ok=True)
        r = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={self.size}", "tmpfs", self.path],
                           capture_output=True, text=True)
        self.mounted = r.returncode == 0
        return self.mounted

    def grow(self, size):
        subprocess.run(["mount", "-o", f"remount,size={size}", self.path], check=True)

    def unmount(self):
        if self.mounted:
            subprocess.run(["umount", "-l", self.path])
            self.mounted = False


with tempfile.TemporaryDirectory() as tmp:
    tiny = read(os.path.join(root, "data/scenes/tiny/footpad-impact.yaml"))
    peak = read(os.path.join(root, "data/scenes/tiny/footpad-impact-peak.yaml"))
    assert "  snapshot_every_steps: 0\n" in peak
    # The tiny impact run past its force peak (about 4.3 ms) with a checkpoint every 20 steps.
    scene_text = peak + "  checkpoint_every_steps: 20\n"
    scene = os.path.join(tmp, "scene.yaml")
    write(scene, scene_text)
    reference = os.path.join(tmp, "reference")
    r = run("run", scene, "-o", reference, "--engine", "cpu", "-q")
    check(r.returncode == 0, "reference run exits 0: " + r.stderr[-400:])
    want = summary_numbers(reference)
    ref = json.load(open(os.path.join(reference, "summary.json")))
    check(ref["stop_reason"] == "end_time" and ref["time"]["end_time_s"] == 0.006,
          f"the run ends exactly at end_time_s: {ref['time']['end_time_s']!r}, {ref['stop_reason']}")
    check("stopped (end_time)" in r.stdout, "the printed result says why it stopped: " + r.stdout)
    rows = [line.split(",") for line in read(os.path.join(reference, "timeseries.csv")).splitlines()
            if line and not line.startswith("#")]
    force = [float(r[rows[0].index("footpad_axial_force_n")]) for r in rows[1:]]
    depth = [float(r[rows[0].index("footpad_penetration_depth_m")]) for r in rows[1:]]
    check(0 < force.index(max(force)) < len(force) - 1 and force[-1] < 0.9 * max(force),
          f"footpad-impact-peak: a real force peak, inside the run ({want[1]} s, {force[-1]} < {max(force)} N)")
    check(0 < depth.index(max(depth)) < len(depth) - 1 and depth[-1] < max(depth),
          "footpad-impact-peak: a real depth maximum, inside the run")
    check(not ref["scene"]["file"].startswith("/"), "summary.json scene.file is relative: " + ref["scene"]["file"])

    # ---- A full disk.
    disk = Tmpfs(os.path.join(tmp, "disk"), "300k")
    if disk.mount():
        try:
            d = os.path.join(disk.path, "step0")
            r = run("run", scene, "-o", d, "--engine", "cpu", "-q")
            check(r.returncode == 1, f"full at step 0: exit 1 (not a crash), got {r.returncode}: " + r.stderr[-400:])
            failed = read(os.path.join(d, "FAILED")) if os.path.exists(os.path.join(d, "FAILED")) else ""
            check("No space left on device" in failed or "can't write data" in failed,
                  "full at step 0: FAILED gives the reason: " + failed[:300])
            check("stop_reason failed" in failed, "FAILED names the stop reason")
            check("FAILED" in r.stderr and not os.path.exists(os.path.join(d, "RUNNING")), "no stale RUNNING")
            r = run("run", "--restart", d, "-q")
            check(r.returncode == 2 and "before its first checkpoint" in r.stderr,
                  "a run that failed before its first checkpoint: restart refused, saying why: " + r.stderr[-300:])
            shutil.rmtree(d)
            # Full at the step-20 checkpoint (step 0's outputs take about 3.6 MB, each checkpoint 2.3 MB).
            disk.grow("5500k")
            d = os.path.join(disk.path, "later")
            r = run("run", scene, "-o", d, "--engine", "cpu", "-q")
            check(r.returncode == 1 and "checkpoint_000000000020.h5" in r.stderr,
                  f"full at a later checkpoint: exit 1 naming it, got {r.returncode}: " + r.stderr[-400:])
            check(os.path.exists(os.path.join(d, "FAILED")), "full later: FAILED written")
            check(checkpoint_steps(d) == [0], f"the good checkpoint is kept: {checkpoint_steps(d)}")
            disk.grow("100m")
            r = run("run", "--restart", d, "-q")
            check(r.returncode == 0, "the FAILED run continues once there is room: " + r.stderr[-500:])
            if r.returncode == 0:
                check(summary_numbers(d) == want, f"continued: the uninterrupted run's numbers {summary_numbers(d)}")
                check(sorted(os.listdir(d)) == sorted(os.listdir(reference)),
                      f"continued: the files of a completed run, no .incomplete: {sorted(os.listdir(d))}")
        finally:
            disk.unmount()
    else:
        print("SKIP (no tmpfs: mount needs root with CAP_SYS_ADMIN): the later-checkpoint case; "
              "a per-file size limit (RLIMIT_FSIZE) stands in for the step-0 case")
        d = os.path.join(tmp, "fsize")
        limit = lambda: resource.setrlimit(resource.RLIMIT_FSIZE, (1 << 20, 1 << 20))
        p = subprocess.run([sph, "run", scene, "-o", d, "--engine", "cpu", "-q"], capture_output=True, text=True,
                           preexec_fn=limit)
        check(p.returncode == 1, f"a file over the size limit: exit 1, got {p.returncode}: " + p.stderr[-400:])
        check(os.path.exists(os.path.join(d, "FAILED")), "FAILED written")

    # ---- An orphaned run: its folder removed, a new run at the same path.
    orphan_scene = os.path.join(tmp, "orphan.yaml")
    write(orphan_scene, scene_text.replace("snapshot_every_steps: 0", "snapshot_every_steps: 10"))
    shared = os.path.join(tmp, "shared")
    first = start("run", orphan_scene, "-o", shared, "--engine", "cpu", "-q")
    if check(wait_for_checkpoint_after(shared, first, 0) or os.path.exists(os.path.join(shared, "RUNNING")),
             "orphan: the first run is going"):
        shutil.rmtree(shared)
        second = start("run", orphan_scene, "-o", shared, "--engine", "cpu", "-q")
        _, first_err = first.communicate()
        _, second_err = second.communicate()
        check(first.returncode == 1 and "no longer this run's" in first_err,
              f"orphan: stops with exit 1, saying so ({first.returncode}): " + first_err[-300:])
        check(second.returncode == 0, "the new run completes: " + second_err[-300:])
        s = json.load(open(os.path.join(shared, "summary.json")))
        check(s["restarts"]["count"] == 0 and summary_numbers(shared) == want,
              "the new run's results are its own (the orphan wrote nothing into them)")
        check(not os.path.exists(os.path.join(shared, "FAILED")), "the orphan wrote no FAILED into the new run")
        xdmf = read(os.path.join(shared, "snapshots.xdmf"))
        check(xdmf.count("<Time ") == len(os.listdir(os.path.join(shared, "snapshots"))),
              "the snapshot index lists the new run's snapshots only")

    # The same with the folder moved away instead of removed: the orphan marks the moved folder.
    moved = os.path.join(tmp, "moved")
    first = start("run", orphan_scene, "-o", shared + "2", "--engine", "cpu", "-q")
    if check(wait_for_checkpoint_after(shared + "2", first, 0), "moved: the first run is going"):
        os.rename(shared + "2", moved)
        second = start("run", orphan_scene, "-o", shared + "2", "--engine", "cpu", "-q")
        first.communicate()
        second.communicate()
        failed = read(os.path.join(moved, "FAILED")) if os.path.exists(os.path.join(moved, "FAILED")) else ""
        check(first.returncode == 1 and "stop_reason directory_lost" in failed and
              not os.path.exists(os.path.join(moved, "RUNNING")),
              "moved: the orphan marks its moved folder FAILED (directory_lost): " + failed[:200])
        check(second.returncode == 0 and not os.path.exists(os.path.join(shared + "2", "FAILED")) and
              summary_numbers(shared + "2") == want, "moved: the new run at the old path is untouched")

    # ---- A live reader, and a restart with the reader holding the file open.
    try:
        import h5py
    except ImportError:
        h5py = None
        print("SKIP (no h5py): the live reader")
    if h5py is not None:
        live = os.path.join(tmp, "live")
        proc = start("run", scene, "-o", live, "--engine", "cpu", "-q")
        if check(wait_for_checkpoint_after(live, proc, 19), "live: a checkpoint after step 19"):
            rows = None
            for attempt in range(5):  # a reader that opens during a flush may have to try again
                try:
                    with h5py.File(os.path.join(live, "timeseries.h5"), "r") as f:
                        rows = len(f["timeseries/step"])
                    break
                except OSError as err:
                    print("reader retry:", err)
                    time.sleep(0.2)
            check(rows is not None and rows >= 20, f"h5py reads the live run's time series ({rows} rows)")
            proc.send_signal(2)
            proc.wait()
            check(proc.returncode == 4, "live: SIGINT, exit 4")
            held = h5py.File(os.path.join(live, "timeseries.h5"), "r")
            # A restart that must be refused (a scene that is not the run's) leaves everything as it was.
            before = snapshot_of_files(live)
            write(os.path.join(tmp, "other.yaml"), scene_text.replace("mass_kg: 1.5", "mass_kg: 1.6"))
            r = run("run", os.path.join(tmp, "other.yaml"), "--restart", live, "-q")
            check(r.returncode == 2, "a refused restart: exit 2: " + r.stderr[-300:])
            check(snapshot_of_files(live) == before, "a refused restart leaves every file byte for byte as it was")
            r = run("run", "--restart", live, "-q")
            check(r.returncode == 0, "a restart with a reader holding timeseries.h5 open completes: " + r.stderr[-400:])
            check(len(held["timeseries/step"]) >= 1, "the reader still reads the file it holds")
            held.close()
            if r.returncode == 0:
                check(summary_numbers(live) == want, "live: continued to the uninterrupted run's numbers")
                with h5py.File(os.path.join(live, "timeseries.h5"), "r") as f:
                    check(list(f["timeseries/step"][:]) == list(h5py.File(os.path.join(reference, "timeseries.h5"),
                                                                           "r")["timeseries/step"][:]),
                          "the rebuilt timeseries.h5 holds every step once")

    # ---- A damaged checkpoint: one flipped byte in the newest.
    damaged = os.path.join(tmp, "damaged")
    proc = start("run", scene, "-o", damaged, "--engine", "cpu", "-q")
    if check(wait_for_checkpoint_after(damaged, proc, 39), "damaged: a checkpoint after step 39"):
        proc.send_signal(2)
        proc.wait()
        newest = os.path.join(damaged, "checkpoints", "checkpoint_%012d.h5" % checkpoint_steps(damaged)[-1])
        offset = None
        if h5py is not None:  # a byte inside the largest particle array, where a flip changes the physics
            with h5py.File(newest, "r") as f:
                arrays = [f["engine_data"][k] for k in f["engine_data"] if isinstance(f["engine_data"][k], h5py.Dataset)]
                largest = max(arrays, key=lambda a: a.nbytes)
                offset = largest.id.get_offset() + largest.nbytes // 2 + 5
        data = bytearray(read(newest, "rb"))
        data[offset if offset is not None else len(data) * 3 // 5] ^= 0xFF
        with open(newest, "wb") as f:
            f.write(data)
        r = run("run", "--restart", damaged, "-q")
        check(r.returncode == 0 and "warning" in r.stderr and ("damaged" in r.stderr or "HDF5" in r.stderr),
              "a damaged newest checkpoint: warned, the one before used: " + r.stderr[-500:])
        if r.returncode == 0:
            check(summary_numbers(damaged) == want, "damaged: the uninterrupted run's numbers, bit for bit")

    # ---- max_steps.
    capped = os.path.join(tmp, "capped")
    write(os.path.join(tmp, "capped.yaml"), scene_text + "  max_steps: 12\n")
    r = run("run", os.path.join(tmp, "capped.yaml"), "-o", capped, "--engine", "cpu", "-q")
    s = json.load(open(os.path.join(capped, "summary.json"))) if r.returncode == 0 else {}
    check(s.get("stop_reason") == "max_steps" and s["steps"]["total"] == 12 and "run.max_steps = 12" in
          s.get("stop_detail", ""), f"max_steps: stop_reason recorded: {s.get('stop_reason')}, {s.get('stop_detail')}")
    check("stopped (max_steps)" in r.stdout, "max_steps: the printed result says so")

    # ---- Input that cannot be read.
    r = run("validate", "/dev/zero")
    check(r.returncode == 2 and "larger than 1048576 bytes" in r.stderr, "/dev/zero: refused unread: " + r.stderr)
    big = os.path.join(tmp, "big.yaml")
    with open(big, "w") as f:
        f.write(scene_text)
        f.write("#" + "x" * (300 << 20) + "\n")  # 300 MB
    limited = lambda: resource.setrlimit(resource.RLIMIT_AS, (1 << 30, 1 << 30))
    p = subprocess.run([sph, "validate", big], capture_output=True, text=True, preexec_fn=limited)
    check(p.returncode == 2 and "larger than" in p.stderr, "a 300 MB file under a 1 GiB memory limit: exit 2: " +
          p.stderr[-300:])
    os.remove(big)
    p = subprocess.run([sph, "run", scene, "-o", os.path.join(tmp, "threads"), "--engine", "cpu", "-q", "--threads",
                        "4096"], capture_output=True, text=True, preexec_fn=lambda: resource.setrlimit(
                            resource.RLIMIT_AS, (4 << 30, 4 << 30)))
    check(p.returncode == 2 and "--threads 4096" in p.stderr and not os.path.exists(os.path.join(tmp, "threads")),
          f"--threads 4096 under a 4 GiB limit: refused before any folder, exit 2 ({p.returncode}): " + p.stderr[-300:])

    # validate says what run says: memory and name length.
    huge = os.path.join(tmp, "huge.yaml")
    write(huge, tiny.replace("particle_spacing_m: 0.008", "particle_spacing_m: 0.0005"))
    v = run("validate", huge, "--engine", "cpu")
    rr = run("run", huge, "-o", os.path.join(tmp, "huge"), "--engine", "cpu", "-q")
    check(v.returncode == 2 and rr.returncode == 2, f"too large for memory: validate and run both refuse "
          f"({v.returncode}, {rr.returncode})")
    check(v.stderr.strip() == rr.stderr.strip() and "more than the" in v.stderr,
          "validate and run give the same words: " + v.stderr[-300:] + " | " + rr.stderr[-300:])
    long_name = os.path.join(tmp, "long.yaml")
    write(long_name, tiny.replace("name: footpad-impact-tiny", "name: " + "n" * 300))
    v = run("validate", long_name)
    check(v.returncode == 2 and "a name of 300 characters" in v.stderr, "a 300-character name: invalid: " + v.stderr)

    # ---- Small things.
    r = run("--version")
    check(r.returncode == 0 and r.stdout.startswith("sph ") and "commit" in r.stdout, "--version: " + r.stdout)
    r = run("simulate", scene)
    check(r.returncode == 2 and "unknown command 'simulate'" in r.stderr, "an unknown command is named: " + r.stderr)
    r = run("run", scene, "-o", "", "-q")
    check(r.returncode == 2 and "-o: an empty path" in r.stderr, "-o '' refused: " + r.stderr)
    work = os.path.join(tmp, "work")
    os.makedirs(work)
    quick = os.path.join(tmp, "quick.yaml")
    write(quick, tiny + "  max_steps: 2\n")
    pair = [subprocess.Popen([sph, "run", quick, "--engine", "cpu", "-q"], cwd=work, stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True) for _ in range(2)]
    codes = [p.wait() for p in pair]
    folders = sorted(os.listdir(os.path.join(work, "runs")))
    check(codes == [0, 0] and len(folders) == 2, f"two runs of one scene at once: both complete in their own "
          f"folders {folders} ({codes})")
    # Its messages go into a pipe that closes after the first byte: every later write meets EPIPE.
    piped = subprocess.run(f"'{sph}' run '{quick}' -o '{os.path.join(tmp, 'piped')}' --engine cpu 2>&1 | head -c 1; "
                           "echo \"status ${PIPESTATUS[0]}\" >&2", shell=True, capture_output=True, text=True,
                           executable="/bin/bash")
    check("status 0" in piped.stderr and os.path.exists(os.path.join(tmp, "piped", "summary.json")),
          "a run piped into head keeps running and completes: " + piped.stderr[-300:])

finish()
