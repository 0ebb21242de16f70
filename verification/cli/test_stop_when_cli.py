#!/usr/bin/env python3
"""The early stop, run.stop_when (issue 16, item 2), through the program.

Usage: test_stop_when_cli.py PATH_TO_SPH REPO_ROOT
The tiny impact (data/scenes/tiny/footpad-impact-peak.yaml: force and depth peak at 4.3 ms,
the pad leaves the soil at about 8 ms) to 10.5 ms, CPU engine:
  - with stop_when free_flight (flight_force_ratio 0.3, flight_window_s 1 ms, the defaults being
    for the paper's beds: the tiny pad lifts a clump of cohesive soil that pulls at it with
    0.1-0.2 W for 10 ms more): stops before its end time with stop_reason free_flight, a
    stop_detail naming the body, the window's start and the step, the printed result saying so;
    its peak axial force and maximum depth (values and times) equal, bit for bit, those of the
    same scene run to its end without the early stop, and its time-series rows are that run's
    first rows;
  - killed (SIGKILL) after a checkpoint inside the flight window and continued with
    `sph run --restart`: stops at the same step with the same summary and time series;
  - settling does not stop a run: with 5 ms of settling and at_rest criteria that the held body
    meets throughout the settling (speed 0, 0 < F_z < 2 W with rest_force_ratio 1), the run ends
    at end_time.
Standard library only. Prints 'N passed, N failed' and exits nonzero on any failure.
"""
import csv
import json
import os
import re
import signal
import sys
import tempfile
import time

from cli_checks import Program, check, checkpoint_steps, finish, summary

sph, root = sys.argv[1], sys.argv[2]
program = Program(sph)


def read(path):
    with open(path) as f:
        return f.read()


def write(path, text):
    with open(path, "w") as f:
        f.write(text)


def rows(run_dir):
    with open(os.path.join(run_dir, "timeseries.csv")) as f:
        table = list(csv.reader(line for line in f if not line.startswith("#")))
    return table[0], table[1:]


BODY_KEYS = ["peak_axial_force_n", "peak_axial_force_time_s", "max_penetration_depth_m",
             "max_penetration_depth_time_s", "max_displacement_from_start_m"]

peak = read(os.path.join(root, "data/scenes/tiny/footpad-impact-peak.yaml"))
assert "  end_time_s: 0.006\n" in peak
base = peak.replace("  end_time_s: 0.006\n", "  end_time_s: 0.0105\n")
stop_when = ("  stop_when: {free_flight: true, flight_force_ratio: 0.3, flight_window_s: 0.001}\n")

with tempfile.TemporaryDirectory() as tmp:
    full_scene, stop_scene = os.path.join(tmp, "full.yaml"), os.path.join(tmp, "stop.yaml")
    write(full_scene, base)
    write(stop_scene, base + stop_when + "  checkpoint_every_steps: 2\n")
    full, stopped = os.path.join(tmp, "full"), os.path.join(tmp, "stopped")
    t0 = time.time()
    r_full = program.run("run", full_scene, "-o", full, "--engine", "cpu", "--threads", "2", "-q")
    t1 = time.time()
    r_stop = program.run("run", stop_scene, "-o", stopped, "--engine", "cpu", "--threads", "2", "-q")
    t2 = time.time()
    print(f"full run {t1 - t0:.1f} s, stopped run {t2 - t1:.1f} s")
    check(r_full.returncode == 0, "full run exits 0: " + r_full.stderr[-400:])
    check(r_stop.returncode == 0, "stopped run exits 0: " + r_stop.stderr[-400:])
    f, s = summary(full), summary(stopped)
    check(f["stop_reason"] == "end_time", f"the full run ends at its end time: {f['stop_reason']}")
    check(s["stop_reason"] == "free_flight", f"stop_reason free_flight: {s['stop_reason']!r}")
    check(s["steps"]["total"] < f["steps"]["total"] and s["time"]["end_time_s"] < 0.0105,
          f"stopped early: {s['steps']['total']} of {f['steps']['total']} steps, at {s['time']['end_time_s']} s")
    detail = s.get("stop_detail", "")
    print("stop_detail:", detail)
    m = re.search(r"footpad in free flight after its rebound since impact time (\S+) s, for "
                  r"run.stop_when.flight_window_s = 0.001 s .*stopped at impact time (\S+) s \(step (\d+)\)", detail)
    check(m is not None, "stop_detail names the body, the window's start and the step: " + detail)
    if m:
        since, at, step = float(m.group(1)), float(m.group(2)), int(m.group(3))
        check(step == s["steps"]["total"] and abs(at - s["time"]["end_time_s"]) <= 1e-5 * at,  # 6 digits
              f"stop_detail's step {step} and time {at} are the run's last: {s['steps']['total']}, "
              f"{s['time']['end_time_s']}")
        check(0.001 - 2e-8 <= at - since < 0.0011, f"the stop comes one window after the flight began: {at} - {since}")
        check(since > f["bodies"][0]["max_penetration_depth_time_s"],
              "the flight begins after the deepest point")
    check("stopped (free_flight): footpad in free flight" in r_stop.stdout,
          "the printed result names the stop: " + r_stop.stdout[-600:])
    for k in BODY_KEYS:
        check(s["bodies"][0][k] == f["bodies"][0][k],
              f"{k} of the stopped run {s['bodies'][0][k]!r} == the full run's {f['bodies'][0][k]!r} (bit for bit)")
    check(f["bodies"][0]["peak_axial_force_time_s"] < 0.006 and f["bodies"][0]["max_penetration_depth_time_s"] < 0.006,
          "the maxima are real ones (reached before 6 ms, well before the end)")
    header, stop_rows = rows(stopped)
    _, full_rows = rows(full)
    check(stop_rows == full_rows[:len(stop_rows)] and len(stop_rows) < len(full_rows),
          "the stopped run's time series is the full run's first rows")
    resolved = read(os.path.join(stopped, "scene.resolved.yaml"))
    check("    free_flight: true\n" in resolved and "    flight_window_s: 0.001\n" in resolved,
          "scene.resolved.yaml records run.stop_when")

    # Killed inside the flight window, continued: the same stop step.
    if m:
        step_col = header.index("step")
        time_col = header.index("time_s")
        since_step = next(int(float(r[step_col])) for r in stop_rows if float(r[time_col]) >= since)
        killed = os.path.join(tmp, "killed")
        proc = program.start("run", stop_scene, "-o", killed, "--engine", "cpu", "--threads", "2", "-q")
        deadline, inside = time.time() + 300, None
        while time.time() < deadline and proc.poll() is None:
            later = [c for c in checkpoint_steps(killed) if since_step < c < step]
            if later:
                inside = later[-1]
                break
            time.sleep(0.01)
        proc.send_signal(signal.SIGKILL)
        proc.communicate()
        check(inside is not None and not os.path.exists(os.path.join(killed, "summary.json")),
              f"killed after a checkpoint inside the window (steps {since_step}..{step}): {inside}")
        r = program.run("run", "--restart", killed, "-q")
        check(r.returncode == 0, "the restart completes: " + r.stderr[-400:])
        if os.path.exists(os.path.join(killed, "summary.json")):
            k = summary(killed)
            restart_from = k["restarts"]["from_steps"]
            check(len(restart_from) == 1 and since_step < restart_from[0] < step,
                  f"continued from inside the window: {restart_from}")
            check(k["stop_reason"] == s["stop_reason"] and k["stop_detail"] == s["stop_detail"],
                  "the continued run stops for the same reason with the same detail: " + k.get("stop_detail", ""))
            check(k["steps"] == s["steps"], f"at the same step: {k['steps']} == {s['steps']}")
            for key in BODY_KEYS + ["final_penetration_depth_m", "final_velocity_z_m_s"]:
                check(k["bodies"][0][key] == s["bodies"][0][key], f"continued run's {key} bit for bit")
            check(read(os.path.join(killed, "timeseries.csv")) == read(os.path.join(stopped, "timeseries.csv")),
                  "the continued run's timeseries.csv is the uninterrupted one's")

    # Settling never stops a run. The held pad rests on the bed (gap 0): speed 0 and a small
    # upward force, inside the at-rest band of rest_force_ratio 1 (0 < F_z < 2 W) for all of the
    # 5 ms of settling, 2.5 times rest_window_s; released, it falls and oscillates faster than
    # rest_speed_m_s except for moments shorter than the window.
    assert peak.rstrip("\n").endswith("snapshot_every_steps: 0")  # run: is the file's last block
    settle_text = (peak.replace("    initial_gap_m: 0.002\n", "    initial_gap_m: 0.0\n")
                   .replace("    velocity_m_s: [0, 0, -4]\n", "    velocity_m_s: [0, 0, 0]\n")
                   .replace("  end_time_s: 0.006\n", "  end_time_s: 0.003\n")
                   + "  stop_when: {at_rest: true, rest_force_ratio: 1, rest_window_s: 0.002, rest_speed_m_s: 0.005}\n"
                   + "initial_state:\n  settling: {duration_s: 0.005}\n")
    settle_scene, settled = os.path.join(tmp, "settle.yaml"), os.path.join(tmp, "settled")
    write(settle_scene, settle_text)
    r = program.run("run", settle_scene, "-o", settled, "--engine", "cpu", "--threads", "2", "-q")
    check(r.returncode == 0, "the settling run exits 0: " + r.stderr[-400:] + r.stdout[-400:])
    if os.path.exists(os.path.join(settled, "summary.json")):
        st = summary(settled)
        check(st["stop_reason"] == "end_time", f"settling did not stop it: {st['stop_reason']} {st.get('stop_detail')}")
        header, table = rows(settled)
        weight = 1.5 * 9.81
        during = [r for r in table if float(r[header.index("time_s")]) < 0]
        held = [r for r in during if float(r[header.index("footpad_velocity_z_m_s")]) == 0.0 and
                0 < float(r[header.index("footpad_axial_force_n")]) < 2 * weight]
        span = float(during[-1][header.index("time_s")]) - float(during[0][header.index("time_s")]) if during else 0
        check(len(during) > 0 and len(held) == len(during) and span >= 0.004,
              f"the held pad met the at-rest condition at every settling row ({len(held)} of {len(during)}, "
              f"over {span:.4g} s: the criteria would have fired had settling counted)")

finish()
