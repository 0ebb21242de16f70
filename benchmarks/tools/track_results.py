#!/usr/bin/env python3
"""Kernel performance over runs (issue 18, item 4): reads every Google Benchmark JSON under
benchmarks/results/ and shows, per benchmark and per GPU model (or CPU), the time per step and
the benchmark's rate counter over the runs, in file date and run order; flags every change
above the threshold (5 %) between consecutive runs of one benchmark on one card model.

Usage (from the repository root, Debian's python3 with matplotlib):
  /usr/bin/python3 benchmarks/tools/track_results.py [--results benchmarks/results]
      [--out benchmarks/results/tracking] [--threshold 0.05] [--fail-on-change[=latest]]
      [--no-plot]

Writes OUT/tracking.md (the table, also printed), OUT/tracking.csv (one row per benchmark and
run) and OUT/tracking.png (one panel pair per benchmark family: time and rate). Exit status 0;
1 only with --fail-on-change when a change above the threshold was flagged (=latest: only
changes into the newest run on each card model count); 2 when no benchmark result could be
read, an argument is wrong or matplotlib is missing (the table and CSV are written first).

What is read, and from where (each value's source is written beside it in the table):
  - A file is one run. Its name is DATE-gpu-CARD-runN[-TAG].json or
    DATE-cpu-reference-MACHINE[-runN][-TAG].json; files with the same date and run number
    are one run (e.g. ...-run11.json and ...-run11-kernels.json). Runs are ordered by the
    file date, then the run number (files without one after the numbered runs of their
    date), then Google Benchmark's context date.
  - Shapes: one binary's --benchmark_out (context + benchmarks); several binaries merged
    into one "benchmarks" list (family_index starts again at 0 for each binary; the names of
    the binaries from context "executables", or a nested "<name>_context", else only the
    restart); several documents in one file (a JSON list, a JSON object of documents, or
    documents written one after the other); repetitions with aggregates (the median is
    used, else the mean). Rows with error_occurred or skipped are left out with a note; a
    JSON without a "benchmarks" list is skipped with a note.
  - GPU model, commit, precision: Google Benchmark context keys if a binary adds them
    (CONTEXT_KEYS), else the benchmark's label as bench_gpu_engine.cpp, bench_gpu_kernels.cu
    and bench_cpu_engine.cpp write it ("<GPU name>, compute capability ... | float32 ...
    commit <hash>"), else the file name (the card, the CPU machine) or, for the commit, the
    first commit named in the results README's entry for the file.
  - Time: real_time per iteration in ms (manual time for the micro-benchmarks); rate: the
    first of RATE_COUNTERS the benchmark reports; memory: the first of BYTES_COUNTERS.
"""
import argparse
import csv
import io
import json
import math
import os
import re
import sys

# Context keys a benchmark binary may add (benchmark::AddCustomContext), first found wins.
CONTEXT_KEYS = {
    "device": ("gpu", "gpu_model", "gpu_name", "device"),
    "commit": ("commit", "build_commit", "sph_commit", "git_commit"),
    "precision": ("precision",),
}
# Rate counters, in order of preference: the engines' particle_steps_per_s, the
# micro-benchmarks' updates_per_s (BM_GpuStressUpdate) and particles_per_s
# (BM_GpuBodyReduction), Google Benchmark's own items_per_second.
RATE_COUNTERS = ("particle_steps_per_s", "updates_per_s", "particles_per_s", "items_per_second")
# Memory counters: measured on the device (GPU engine), the engine's estimate (CPU engine,
# then the GPU engine's own estimate).
BYTES_COUNTERS = ("device_bytes_per_particle", "bytes_per_particle_est",
                  "estimated_bytes_per_particle")
TIME_UNIT_MS = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}
# Parts of a Google Benchmark name that are run options, not the benchmark.
RUN_OPTION_RE = re.compile(r"^(min_time|min_warmup_time|iterations|repeats):")
RUN_OPTION_WORDS = {"real_time", "manual_time", "process_time"}
BENCHMARK_KEYS = ("name", "real_time")
OUTPUT_DIR_NAME = "tracking"
# A change of exactly the threshold is not above it: rounding of (b - a) / a is forgiven.
BOUNDARY_SLACK = 1e-9
DEFAULT_THRESHOLD = 0.05


class NotBenchmark(Exception):
    """A JSON file that holds no Google Benchmark output (the message says what it holds)."""


# --------------------------------------------------------------------------- file names
def parse_file_name(file_name):
    """DATE-gpu-CARD-runN[-TAG].json, DATE-cpu-reference-MACHINE[-runN][-TAG].json -> dict
    (stem, date, kind 'gpu'/'cpu'/None, machine, run (int or None), tag); missing parts None."""
    stem = os.path.basename(file_name)
    if stem.endswith(".json"):
        stem = stem[:-5]
    info = {"stem": stem, "date": None, "kind": None, "machine": None, "run": None, "tag": None}
    rest = stem
    m = re.match(r"^(\d{4}-\d{2}-\d{2})-?(.*)$", stem)
    if m:
        info["date"], rest = m.group(1), m.group(2)
    tokens = [t for t in rest.split("-") if t]
    if tokens and tokens[0].lower() in ("gpu", "cpu"):
        info["kind"] = tokens.pop(0).lower()
    run_index = next((i for i, t in enumerate(tokens) if re.fullmatch(r"run\d+", t)), None)
    if run_index is not None:
        info["run"] = int(tokens[run_index][3:])
        machine, tag = tokens[:run_index], tokens[run_index + 1:]
    else:
        machine, tag = tokens, []
    if info["kind"] == "gpu" and len(machine) > 1:   # the card is one word (h100, h200, a6000)
        machine, tag = machine[:1], machine[1:] + tag
    if info["kind"] == "cpu" and machine and machine[0] == "reference":
        machine = machine[1:]
    info["machine"] = "-".join(machine) or None
    info["tag"] = "-".join(tag) or None
    return info


def run_identity(info):
    """Files of one date and run number are one run; a file without a run number is its own."""
    return (info["date"] or "", info["run"]) if info["run"] is not None else (info["date"] or "",
                                                                              info["stem"])


def run_label(info):
    if info["run"] is not None:
        return f"run {info['run']}"
    stem = info["stem"]
    return stem[len(info["date"]) + 1:] if info["date"] and len(stem) > len(info["date"]) else stem


# --------------------------------------------------------------------------- documents
def _find_documents(obj, depth=0):
    """Google Benchmark documents in a parsed JSON value: the value itself, the items of a
    list, or the values of an object (a file of several binaries), two levels deep."""
    if isinstance(obj, dict) and isinstance(obj.get("benchmarks"), list):
        return [obj]
    if depth >= 2:
        return []
    if isinstance(obj, list):
        items = obj
    elif isinstance(obj, dict):
        items = list(obj.values())
    else:
        return []
    found = []
    for item in items:
        found.extend(_find_documents(item, depth + 1))
    return found


def load_documents(path):
    """-> (documents, shape words). Raises NotBenchmark for a JSON without benchmark output and
    ValueError for a file that is not JSON."""
    with open(path, encoding="utf-8") as f:
        text = f.read()
    shape = []
    try:
        values = [json.loads(text)]
    except json.JSONDecodeError as first_error:
        decoder, values, i = json.JSONDecoder(), [], 0
        try:
            while True:
                while i < len(text) and text[i].isspace():
                    i += 1
                if i >= len(text):
                    break
                value, i = decoder.raw_decode(text, i)
                values.append(value)
        except json.JSONDecodeError:
            raise ValueError(f"not JSON: {first_error}") from None
        shape.append(f"{len(values)} JSON documents one after the other")
    documents = []
    for value in values:
        documents.extend(_find_documents(value))
    if not documents:
        top = values[0]
        if isinstance(top, dict):
            what = "an object with keys " + ", ".join(sorted(top)[:8])
        else:
            what = f"a JSON {type(top).__name__}"
        raise NotBenchmark(f"no Google Benchmark 'benchmarks' list ({what})")
    if len(values) == 1 and len(documents) > 1:
        shape.append(f"{len(documents)} documents in one JSON "
                     f"{'list' if isinstance(values[0], list) else 'object'}")
    return documents, shape


def split_binaries(document):
    """A document's benchmarks by binary: -> [(binary name, context, rows)], shape words.
    Google Benchmark numbers each binary's families (family_index) and each family's
    instances (per_family_instance_index) from 0, so a row placed before the one above it, or
    at the same place under another name, starts the next binary of a merged file."""
    context = document.get("context") if isinstance(document.get("context"), dict) else {}
    segments, previous = [[]], None
    for row in document["benchmarks"]:
        if not isinstance(row, dict):
            continue
        place = (row.get("family_index"), row.get("per_family_instance_index"))
        if all(isinstance(v, int) for v in place):
            # repetitions and aggregates of one benchmark share its place and run_name
            if previous is not None and (place < previous[0] or (
                    place == previous[0] and row.get("run_name") != previous[1])):
                segments.append([])
            previous = (place, row.get("run_name"))
        segments[-1].append(row)
    nested = [(k, v) for k, v in context.items() if k.endswith("_context") and isinstance(v, dict)]
    executables = context.get("executables")
    names, contexts, shape = [], [], []
    first = os.path.basename(str(context.get("executable", ""))) or "binary 1"
    if len(segments) == 1:
        names, contexts = [first], [context]
        shape.append(f"one binary ({first})")
    elif isinstance(executables, list) and len(executables) == len(segments):
        names = [os.path.basename(str(e)) for e in executables]
        contexts = [context] + [dict(context, executable=e) for e in executables[1:]]
        shape.append(f"{len(segments)} binaries merged (context 'executables': {', '.join(names)})")
    elif len(nested) == len(segments) - 1:
        names = [first] + [os.path.basename(str(c.get("executable", k))) for k, c in nested]
        contexts = [context] + [c for _, c in nested]
        shape.append(f"{len(segments)} binaries merged (nested "
                     f"{', '.join(repr(k) for k, _ in nested)}: {', '.join(names)})")
    else:
        names = [first] + [f"binary {i + 1}" for i in range(1, len(segments))]
        contexts = [context] * len(segments)
        shape.append(f"{len(segments)} binaries merged without a note of them (family_index "
                     f"restarts; the context is {first}'s)")
    return list(zip(names, contexts, segments)), shape


# --------------------------------------------------------------------------- one row
def normalized_name(run_name):
    """The benchmark without its run options: BM_X/strategy:3/iterations:25/real_time ->
    BM_X/strategy:3; BM_CpuEngineStep/50/min_time:5.000 -> BM_CpuEngineStep/50."""
    parts = [p for p in str(run_name).split("/")
             if p not in RUN_OPTION_WORDS and not RUN_OPTION_RE.match(p)]
    return "/".join(parts)


def parse_label(label):
    """-> dict(device, precision, commit, config): what bench_gpu_engine.cpp,
    bench_gpu_kernels.cu and bench_cpu_engine.cpp write into a benchmark's label."""
    out = {"device": None, "precision": None, "commit": None, "config": None}
    if not isinstance(label, str) or not label.strip():
        return out
    rest = label
    if " | " in label:
        gpu, rest = label.split(" | ", 1)
        model = gpu.split(",")[0].strip()
        if model and model.lower() not in ("none", "unknown cuda device"):
            out["device"] = model
    m = re.search(r"\b(float32|float64)\b", rest)
    if m:
        out["precision"] = m.group(1)
    m = re.search(r"\bcommit\s+(\S+)", rest)
    if m and re.fullmatch(r"[0-9a-fA-F]{6,40}", m.group(1)):
        out["commit"] = m.group(1).lower()
    config = re.sub(r"\bcommit\s+\S+", "", rest)
    config = re.sub(r"\b(float32|float64)\b", "", config)
    out["config"] = " ".join(config.split()) or None
    return out


def _context_value(contexts, field):
    for context in contexts:
        for key in CONTEXT_KEYS[field]:
            value = context.get(key)
            if isinstance(value, (str, int, float)) and str(value).strip():
                return str(value).strip(), f"context '{key}'"
    return None, None


def _number(value):
    return float(value) if isinstance(value, (int, float)) and not isinstance(value, bool) \
        and math.isfinite(value) else None


def summarize_rows(rows):
    """One benchmark's rows of one binary (iterations, repetitions, aggregates) ->
    (row used, statistic words, cv or None); None when every row is an error."""
    good = [r for r in rows if not r.get("error_occurred") and not r.get("skipped")]
    aggregates = {r.get("aggregate_name"): r for r in good if r.get("run_type") == "aggregate"}
    iterations = [r for r in good if r.get("run_type") != "aggregate"]
    cv = aggregates.get("cv", {}).get("real_time")
    cv = _number(cv)
    count = len(iterations) or int(max((_number(r.get("repetitions")) or 0 for r in good), default=0))
    for name in ("median", "mean"):
        if name in aggregates:
            return aggregates[name], f"{name} of {count} repetitions", cv
    if not iterations:
        return None
    if len(iterations) == 1:
        return iterations[0], "one run", cv
    ordered = sorted(iterations, key=lambda r: _number(r.get("real_time")) or 0.0)
    return ordered[(len(ordered) - 1) // 2], f"median of {len(ordered)} repetitions (no aggregate rows)", cv


# --------------------------------------------------------------------------- the results
def readme_commits(results_dir):
    """File name -> the first commit named in the results README's first section that names
    the file (the fall-back for a label without a commit)."""
    path = os.path.join(results_dir, "README.md")
    if not os.path.isfile(path):
        return lambda file_name: None
    with open(path, encoding="utf-8") as f:
        sections = re.split(r"(?m)^## ", f.read())
    commit_re = re.compile(r"(?:SPH_COMMIT=|\b[Cc]ommit\s+)`?([0-9a-f]{7,40})\b")

    def lookup(file_name):
        for section in sections:
            if file_name in section:
                m = commit_re.search(section)
                return m.group(1) if m else None
        return None
    return lookup


def collect(results_dir):
    """Reads every JSON under results_dir (not its tracking/ folder) -> dict with records
    (one per benchmark and file), files (one per file read), skipped and notes (lists of
    strings)."""
    records, files, skipped, notes = [], [], [], []
    readme_commit = readme_commits(results_dir)
    paths = []
    for root, dirs, names in os.walk(results_dir):
        dirs[:] = sorted(d for d in dirs if not (root == results_dir and d == OUTPUT_DIR_NAME))
        paths.extend(os.path.join(root, n) for n in sorted(names) if n.endswith(".json"))
    for path in sorted(paths, key=lambda p: os.path.relpath(p, results_dir)):
        rel = os.path.relpath(path, results_dir).replace(os.sep, "/")
        try:
            documents, file_shape = load_documents(path)
        except NotBenchmark as e:
            skipped.append(f"`{rel}`: not benchmark output: {e}")
            continue
        except (OSError, UnicodeDecodeError, ValueError) as e:
            skipped.append(f"`{rel}`: unreadable: {e}")
            continue
        info = parse_file_name(rel)
        file_records, shape = [], list(file_shape)
        for document in documents:
            binaries, binary_shape = split_binaries(document)
            shape.extend(binary_shape)
            for binary, context, rows in binaries:
                file_records.extend(_records_of_binary(rel, info, binary, context, document,
                                                       rows, readme_commit, shape, notes))
        if not file_records:
            skipped.append(f"`{rel}`: Google Benchmark output without a usable benchmark row")
            continue
        context = documents[0].get("context") if isinstance(documents[0].get("context"), dict) else {}
        files.append({"file": rel, "info": info, "run": run_label(info),
                      "readme_commit": readme_commit(os.path.basename(rel)),
                      "context_date": str(context.get("date", "")), "shape": shape,
                      "records": file_records})
        records.extend(file_records)
    _resolve_file_name_devices(records)
    _order_runs(files, records)
    return {"records": records, "files": files, "skipped": skipped, "notes": notes}


def _records_of_binary(rel, info, binary, context, document, rows, readme_commit, shape, notes):
    out, groups = [], {}
    for row in rows:
        if not all(k in row for k in BENCHMARK_KEYS):
            continue
        groups.setdefault(str(row.get("run_name") or row["name"]), []).append(row)
    top_context = document.get("context") if isinstance(document.get("context"), dict) else {}
    contexts = [context] if context is top_context else [context, top_context]
    for run_name, group in groups.items():
        errors = [r for r in group if r.get("error_occurred") or r.get("skipped")]
        chosen = summarize_rows(group)
        if chosen is None:
            message = errors[0].get("error_message") or errors[0].get("skip_message") or "error"
            notes.append(f"`{rel}`: {run_name} left out: {message}")
            continue
        row, statistic, cv = chosen
        if any((_number(r.get("repetitions")) or 1) > 1 for r in group) or row.get("run_type") == "aggregate":
            words = "repetitions with aggregates (median used)" if row.get("run_type") == "aggregate" \
                else "repetitions without aggregates (median of the rows used)"
            if words not in shape:
                shape.append(words)
        unit = row.get("time_unit", "ns")
        real_time = _number(row.get("real_time"))
        if unit not in TIME_UNIT_MS or real_time is None:
            notes.append(f"`{rel}`: {run_name} left out: time {row.get('real_time')!r} {unit!r}")
            continue
        label = parse_label(row.get("label"))
        record = {"file": rel, "run_id": run_identity(info), "run": run_label(info),
                  "date": info["date"] or str(top_context.get("date", ""))[:10],
                  "run_number": info["run"], "context_date": str(top_context.get("date", "")),
                  "binary": binary, "run_name": run_name, "benchmark": normalized_name(run_name),
                  "time_ms": real_time * TIME_UNIT_MS[unit], "statistic": statistic, "cv": cv,
                  "config": label["config"]}
        record["family"] = record["benchmark"].split("/")[0]
        counters = {k: _number(v) for k, v in row.items() if _number(v) is not None and k not in (
            "family_index", "per_family_instance_index", "repetitions", "repetition_index",
            "threads", "iterations", "real_time", "cpu_time")}
        record["counters"] = counters
        record["rate_counter"] = next((c for c in RATE_COUNTERS if c in counters), None)
        record["rate"] = counters.get(record["rate_counter"]) if record["rate_counter"] else None
        record["bytes_counter"] = next((c for c in BYTES_COUNTERS if c in counters), None)
        record["bytes"] = counters.get(record["bytes_counter"]) if record["bytes_counter"] else None
        for field in ("device", "commit", "precision"):
            value, source = _context_value(contexts, field)
            if value is None and label[field]:
                value, source = label[field], "label"
            record[field], record[field + "_source"] = value, source
        if record["device"] is None:
            if info["kind"] == "cpu" or (info["kind"] is None and "cpu" in binary.lower()):
                machine = info["machine"] or str(top_context.get("host_name", "")) or "unknown"
                record["device"], record["device_source"] = f"CPU {machine}", "file name"
                if not info["machine"]:
                    record["device_source"] = "context host_name"
            elif info["kind"] == "gpu" and info["machine"]:
                record["device"], record["device_source"] = info["machine"].upper(), "file name"
            else:
                record["device"], record["device_source"] = "unknown device", "none"
        if record["commit"] is None:
            commit = readme_commit(os.path.basename(rel))
            record["commit"], record["commit_source"] = (commit, "results README") if commit \
                else ("unknown", "none")
        if record["precision"] is None:
            record["precision"], record["precision_source"] = "unknown", "none"
        out.append(record)
    return out


def _resolve_file_name_devices(records):
    """A card named by the file name only (H100) takes the label's model of the other runs
    when exactly one of them contains it (NVIDIA H100 80GB HBM3); the source says so."""
    known = sorted({r["device"] for r in records if r["device_source"] not in ("file name", "none")})
    for r in records:
        if r["device_source"] == "file name" and not r["device"].startswith("CPU "):
            matches = [k for k in known if re.search(rf"\b{re.escape(r['device'])}\b", k, re.I)]
            if len(matches) == 1:
                r["device"], r["device_source"] = matches[0], "file name, matched to the labels"


def _order_runs(files, records):
    """Run order: file date, run number (files without one after the numbered ones of their
    date), context date, file name."""
    def key(item):
        number = item["run_number"] if item.get("run_number") is not None else math.inf
        return (item["date"] or "", number, item["context_date"], item["file"])
    for f in files:
        f["date"], f["run_number"] = f["info"]["date"] or f["context_date"][:10], f["info"]["run"]
    files.sort(key=key)
    order = {}
    for f in files:
        order.setdefault(run_identity(f["info"]), len(order))
    for f in files:
        f["run_index"] = order[run_identity(f["info"])]
    for r in records:
        r["run_index"] = order[r["run_id"]]
    records.sort(key=lambda r: (r["run_index"], r["file"]))


# --------------------------------------------------------------------------- changes
def relative_change(before, after):
    if before is None or after is None or before == 0:
        return None
    return (after - before) / before


def above_threshold(change, threshold):
    """|change| > threshold; a change of exactly the threshold (to rounding) is not above."""
    return change is not None and abs(change) > threshold * (1 + BOUNDARY_SLACK) + 1e-15


def series_key(record):
    """Runs are compared only within one benchmark, one card model (or CPU) and one precision."""
    return (record["benchmark"], record["device"], record["precision"])


def natural_key(text):
    return [(0, int(t), "") if t.isdigit() else (1, 0, t) for t in re.split(r"(\d+)", text)]


def compute_changes(records, threshold):
    """Sets, on every record, previous (the record of the run before in its series or None),
    change_time, change_rate, flags (list of metric words above threshold) and latest (the
    record belongs to the newest run on its card model, the one --fail-on-change=latest
    looks at). Returns the flagged records in run order."""
    newest_on_card = {}
    for r in records:
        newest_on_card[r["device"]] = max(newest_on_card.get(r["device"], -1), r["run_index"])
    series = {}
    for r in sorted(records, key=lambda r: (r["run_index"], r["file"])):
        series.setdefault(series_key(r), []).append(r)
    other_cards = {}
    for (bench, device, precision), items in series.items():
        other_cards.setdefault((bench, precision), set()).add(device)
    flagged = []
    for key, items in series.items():
        for i, r in enumerate(items):
            previous = items[i - 1] if i > 0 else None
            r["previous"] = previous
            r["latest"] = r["run_index"] == newest_on_card[r["device"]]
            r["other_cards"] = len(other_cards[(key[0], key[2])]) > 1
            r["change_time"] = relative_change(previous["time_ms"], r["time_ms"]) if previous else None
            r["change_rate"] = (relative_change(previous["rate"], r["rate"])
                                if previous and r["rate_counter"] == previous["rate_counter"] else None)
            r["flags"] = []
            if above_threshold(r["change_time"], threshold):
                r["flags"].append("time")
            if above_threshold(r["change_rate"], threshold):
                r["flags"].append("rate")
            if r["flags"]:
                flagged.append(r)
    flagged.sort(key=lambda r: (r["run_index"], r["family"], natural_key(r["benchmark"]), r["device"]))
    return flagged


def direction(record):
    if record["change_time"] is not None and "time" in record["flags"]:
        return "slower" if record["change_time"] > 0 else "faster"
    return "slower" if (record["change_rate"] or 0) < 0 else "faster"


# --------------------------------------------------------------------------- the table
def fmt(value, digits=4):
    if value is None:
        return "–"
    if value == 0:
        return "0"
    magnitude = abs(value)
    if 1e-3 <= magnitude < 1e5:
        text = f"{value:.{digits}g}"
        return text
    mantissa, exponent = f"{value:.{digits - 1}e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def fmt_axis(value):
    """An axis tick: 4 significant digits, trailing zeros dropped (2e8, 1.05e10, 0.6)."""
    text = fmt(value, 4)
    if "e" in text:
        mantissa, exponent = text.split("e")
        return (mantissa.rstrip("0").rstrip(".") if "." in mantissa else mantissa) + "e" + exponent
    return text


def fmt_change(change):
    return "–" if change is None else f"{change * 100:+.1f} %"


def short_commit(commit):
    return commit[:12] if commit and commit != "unknown" else (commit or "unknown")


def _escape(text):
    return str(text).replace("|", "\\|")


def render_markdown(data, flagged, threshold, results_shown):
    records, files = data["records"], data["files"]
    out = io.StringIO()
    w = out.write
    pct = f"{threshold * 100:g} %"
    w("# Benchmark results over runs\n\n")
    w(f"Generated by `/usr/bin/python3 benchmarks/tools/track_results.py --results {results_shown}` "
      f"(do not edit by hand). Every Google Benchmark JSON under `{results_shown}/`; runs in file "
      "date and run order. **Time**: Google Benchmark's `real_time` per iteration, in ms: one "
      "engine step for `BM_GpuStep*`, `BM_GpuPhases*` and `BM_CpuEngineStep`, one kernel call "
      "(manual time, CUDA events) for `BM_GpuStressUpdate` and `BM_GpuBodyReduction`. **Rate**: "
      "the benchmark's own counter (" + ", ".join(f"`{c}`" for c in RATE_COUNTERS) + "). "
      "**Bytes/particle**: `device_bytes_per_particle` (measured on the device), else "
      "`bytes_per_particle_est` (CPU engine). "
      f"A change above {pct} (of the earlier value) between consecutive runs of one benchmark on "
      "one card model and precision is flagged (**⚑**); runs on other cards are never compared. "
      "Where a value comes from other than the benchmark's label or context is said in the runs "
      "table.\n\n")

    w("## Runs\n\n")
    w("| # | run | file | date | device | commit | precision | shape | benchmarks |\n")
    w("|---|---|---|---|---|---|---|---|---|\n")
    for f in files:
        rs = f["records"]
        devices = _joined_with_sources(rs, "device")
        commits = _joined_with_sources(rs, "commit", short_commit)
        precisions = _joined_with_sources(rs, "precision")
        w(f"| {f['run_index'] + 1} | {f['run']} | `{f['file']}` | {f['date']} | {devices} | "
          f"{commits} | {precisions} | {_escape('; '.join(f['shape']))} | {len(rs)} |\n")
    w("\n")

    w("## Overview: time per iteration, ms, by run\n\n")
    w("One row per benchmark, card model and precision (⚑: a change above the threshold from "
      "the run before on that card; the rates and the commits are in the tables per family).\n\n")
    columns = sorted({f["run_index"]: f["run"] for f in files}.items())
    w("| benchmark | device | precision | " + " | ".join(label for _, label in columns) + " |\n")
    w("|---|---|---|" + "---|" * len(columns) + "\n")
    grid = {}
    for r in records:
        grid.setdefault(series_key(r), {}).setdefault(r["run_index"], []).append(r)
    for key in sorted(grid, key=lambda k: (_family_order(k[0].split("/")[0]), natural_key(k[0]), k[1], k[2])):
        cells = []
        for index, _ in columns:
            items = grid[key].get(index, [])
            cells.append(" ".join(fmt(r["time_ms"]) + (" ⚑" if r["flags"] else "") for r in items) or "")
        w(f"| `{key[0]}` | {_short_device(key[1])} | {key[2]} | " + " | ".join(cells) + " |\n")
    w("\n")

    w(f"## Changes above {pct} ({len(flagged)})\n\n")
    if flagged:
        w("| benchmark | device | precision | from → to | time ms | Δ time | rate | Δ rate | |\n")
        w("|---|---|---|---|---|---|---|---|---|\n")
        for r in flagged:
            p = r["previous"]
            w(f"| `{r['benchmark']}` | {r['device']} | {r['precision']} | {p['run']} → {r['run']} "
              f"({short_commit(p['commit'])} → {short_commit(r['commit'])}) | "
              f"{fmt(p['time_ms'])} → {fmt(r['time_ms'])} | {fmt_change(r['change_time'])} | "
              f"{fmt(p['rate'])} → {fmt(r['rate'])} | {fmt_change(r['change_rate'])} | "
              f"⚑ {direction(r)} |\n")
    else:
        w("None.\n")
    w("\n")

    families = {}
    for r in records:
        families.setdefault(r["family"], []).append(r)
    for family in sorted(families, key=_family_order):
        rs = families[family]
        rate_names = sorted({r["rate_counter"] for r in rs if r["rate_counter"]})
        rate_header = rate_names[0] if len(rate_names) == 1 else "rate"
        bytes_names = sorted({r["bytes_counter"] for r in rs if r["bytes_counter"]})
        w(f"## {family}\n\n")
        configs = {}
        for r in rs:
            if r["config"]:
                configs.setdefault(r["benchmark"], [])
                if r["config"] not in configs[r["benchmark"]]:
                    configs[r["benchmark"]].append(r["config"])
        if configs:
            w("Configurations (from the labels): " + "; ".join(
                f"`{b}`: " + " / ".join(f"{_escape(c)}" for c in configs[b])
                for b in sorted(configs, key=natural_key)) + ".\n\n")
        header = f"| benchmark | device | precision | run | commit | time ms | Δ time | {rate_header} | Δ rate |"
        rule = "|---|---|---|---|---|---|---|---|---|"
        if bytes_names:
            header += " bytes/particle |"
            rule += "---|"
        w(header + " statistic | |\n" + rule + "---|---|\n")
        for r in sorted(rs, key=lambda r: (natural_key(r["benchmark"]), r["device"], r["precision"],
                                           r["run_index"], r["file"])):
            rate = fmt(r["rate"]) if len(rate_names) <= 1 or not r["rate_counter"] else \
                f"{fmt(r['rate'])} ({r['rate_counter']})"
            if r["previous"] is None:
                d_time = d_rate = "first on this card" if r["other_cards"] else "first"
            else:
                d_time, d_rate = fmt_change(r["change_time"]), fmt_change(r["change_rate"])
            if r["rate"] is None:
                d_rate = "–"
            mark = f"⚑ {direction(r)}" if r["flags"] else ""
            line = (f"| `{r['benchmark']}` | {r['device']} | {r['precision']} | {r['run']} | "
                    f"{short_commit(r['commit'])} | {fmt(r['time_ms'])} | {d_time} | {rate} | {d_rate} |")
            if bytes_names:
                line += f" {fmt(r['bytes'])} |"
            statistic = r["statistic"] + (f", cv {r['cv'] * 100:.1f} %" if r["cv"] is not None else "")
            w(line + f" {statistic} | {mark} |\n")
        w("\n")
        phase_counters = sorted({k for r in rs for k in r["counters"]
                                 if k.endswith("_ms") or k.endswith("_ms_per_step")})
        if phase_counters:
            w(f"Phase times of `{family}` (ms a step, the benchmark's counters; not flagged):\n\n")
            w("| benchmark | device | run | " + " | ".join(f"`{c}`" for c in phase_counters) + " |\n")
            w("|---|---|---|" + "---|" * len(phase_counters) + "\n")
            for r in sorted(rs, key=lambda r: (natural_key(r["benchmark"]), r["device"], r["run_index"])):
                w(f"| `{r['benchmark']}` | {r['device']} | {r['run']} | " +
                  " | ".join(fmt(r["counters"].get(c)) for c in phase_counters) + " |\n")
            w("\n")

    w("## Notes\n\n")
    notes = list(data["notes"])
    for f in files:
        sources = {}
        for r in f["records"]:
            for field in ("device", "commit", "precision"):
                if r[field + "_source"] not in ("label",) and not str(r[field + "_source"]).startswith("context"):
                    sources.setdefault((field, r[field], r[field + "_source"]), 0)
                    sources[(field, r[field], r[field + "_source"])] += 1
        for (field, value, source), count in sorted(sources.items()):
            why = {"device": "the label names no GPU", "commit": "the label's commit is missing or 'unknown'",
                   "precision": "the label names no precision"}[field]
            notes.append(f"`{f['file']}`: {field} {short_commit(value) if field == 'commit' else value} "
                         f"from the {source} ({why}; {count} of {len(f['records'])} benchmarks)")
    by_family = {}
    for r in records:
        by_family.setdefault(r["family"], set()).add(r["benchmark"])
    for family, names in sorted(by_family.items()):
        if family in names and len(names) > 1:
            runs = sorted({r["run_index"] for r in records if r["benchmark"] == family})
            shown = ", ".join(next(f["run"] for f in files if f["run_index"] == i) for i in runs)
            notes.append(f"`{family}` without arguments ({shown}) is another benchmark than "
                         f"`{family}/...` (the name as the files write it): not compared with them")
    for f in files:
        label_commits = {r["commit"] for r in f["records"] if r["commit_source"] == "label"}
        readme = f.get("readme_commit")
        for commit in sorted(label_commits):
            if readme and not (commit.startswith(readme) or readme.startswith(commit)):
                notes.append(f"`{f['file']}`: the labels' commit {commit} is not the results "
                             f"README's {readme} for this file")
    unnumbered = [f for f in files if f["info"]["run"] is None]
    for f in unnumbered:
        notes.append(f"`{f['file']}`: no run number in the file name: ordered after the numbered "
                     f"runs of {f['date']}")
    if not notes:
        notes.append("None.")
    for n in notes:
        w(f"- {n}\n")
    w("\n## Skipped files\n\n")
    for s in data["skipped"] or ["None."]:
        w(f"- {s}\n")
    return out.getvalue()


def _family_order(family):
    """Engine benchmarks first (paper size, small, phases), then micro-benchmarks, then CPU."""
    order = ["BM_GpuStepFootpadPaperSize", "BM_GpuStepFootpadSmall", "BM_GpuPhasesPaperSize",
             "BM_GpuStressUpdate", "BM_GpuBodyReduction", "BM_CpuEngineStep"]
    return (order.index(family) if family in order else len(order), family)


def _joined_with_sources(records, field, show=lambda v: v):
    seen = []
    for r in records:
        source = r[field + "_source"]
        item = str(show(r[field])) + ("" if source == "label" else f" ({source})")
        if item not in seen:
            seen.append(item)
    return _escape(", ".join(seen))


def write_csv(path, records):
    columns = ["run_index", "run", "file", "date", "device", "device_source", "commit",
               "commit_source", "precision", "precision_source", "binary", "family", "benchmark",
               "run_name", "statistic", "time_ms", "change_time", "rate_counter", "rate",
               "change_rate", "bytes_counter", "bytes_per_particle", "flagged"]
    with open(path, "w", encoding="utf-8", newline="") as f:
        out = csv.writer(f, lineterminator="\n")
        out.writerow(columns)
        for r in sorted(records, key=lambda r: (r["run_index"], r["file"], _family_order(r["family"]),
                                                natural_key(r["benchmark"]))):
            row = dict(r, run_index=r["run_index"] + 1, bytes_per_particle=r["bytes"],
                       flagged=" ".join(r["flags"]))
            out.writerow(["" if row.get(c) is None else (f"{row[c]:.9g}" if isinstance(row[c], float)
                                                        else row[c]) for c in columns])


# --------------------------------------------------------------------------- the plot
def plot(path, data, threshold):
    """One row per benchmark family: time per iteration (left) and the rate counter (right;
    for a family without one, the phase times of its most often run instance). Colour: the
    benchmark's arguments; line and marker: the card; red ring: a flagged change."""
    import textwrap

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

    records, files = data["records"], data["files"]
    runs = {}
    for f in files:
        runs.setdefault(f["run_index"], f)
    families = sorted({r["family"] for r in records}, key=_family_order)
    fig, axes = plt.subplots(len(families), 2, figsize=(17, 3.9 * len(families)), squeeze=False)
    card_styles = {}
    markers, lines = ["o", "s", "^", "D", "v", "P"], ["-", "--", ":", "-."]
    tick_labels = []
    for i in sorted(runs):
        cards = sorted({_short_device(r["device"]) for r in records if r["run_index"] == i})
        tick_labels.append("\n".join(textwrap.wrap(runs[i]["run"], 13) + ["/".join(cards)]))

    def finish(ax, title, values):
        ax.set_title(title, fontsize=10)
        ax.set_xticks(range(len(tick_labels)))
        ax.set_xticklabels(tick_labels, fontsize=7)
        ax.set_xlim(-0.5, len(tick_labels) - 0.5)
        ax.grid(True, alpha=0.3)
        if not values or min(values) <= 0:
            return
        low, high = min(values), max(values)
        if high / low > 3:
            ax.set_yscale("log")
            ax.yaxis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
            ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: fmt_axis(v)))
            ax.yaxis.set_minor_formatter(NullFormatter())
        else:
            # At least +-2 thresholds around the middle, so that noise does not look like a change.
            middle, half = 0.5 * (low + high), 0.5 * (high - low)
            half = max(half * 1.15, 2 * threshold * middle)
            ax.set_ylim(middle - half, middle + half)
            ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: fmt_axis(v)))

    def draw(ax, items, metric, colour, device, label):
        points = [(r["run_index"], r["counters"].get(metric) if metric not in ("time_ms", "rate")
                   else r[metric], r) for r in items]
        points = [p for p in points if p[1] is not None]
        if not points:
            return []
        card = card_styles.setdefault(device, len(card_styles))
        ax.plot([p[0] for p in points], [p[1] for p in points], linestyle=lines[card % len(lines)],
                marker=markers[card % len(markers)], color=colour, label=label, markersize=5)
        for x, y, r in points:
            if r["flags"] and metric in ("time_ms", "rate"):
                ax.plot([x], [y], marker="o", markersize=12, markerfacecolor="none",
                        markeredgecolor="red", markeredgewidth=1.5, linestyle="none")
        return [p[1] for p in points]

    for row, family in enumerate(families):
        rs = [r for r in records if r["family"] == family]
        series = {}
        for r in sorted(rs, key=lambda r: (natural_key(r["benchmark"]), r["device"], r["run_index"])):
            series.setdefault(series_key(r), []).append(r)
        benches = sorted({k[0] for k in series}, key=natural_key)
        colours = plt.get_cmap("tab20" if len(benches) > 10 else "tab10")
        rate_names = sorted({r["rate_counter"] for r in rs if r["rate_counter"]})
        precisions = {k[2] for k in series}
        for col, metric in enumerate(("time_ms", "rate")):
            ax, values = axes[row][col], []
            if metric == "rate" and not rate_names:
                break
            for (bench, device, precision), items in series.items():
                label = (bench.split("/", 1)[1] if "/" in bench else bench) + f" · {_short_device(device)}" \
                    + (f" · {precision}" if len(precisions) > 1 else "")
                values += draw(ax, items, metric, colours(benches.index(bench) % colours.N), device, label)
            title = "time per iteration, ms (real_time)" if metric == "time_ms" else " / ".join(rate_names)
            finish(ax, f"{family}: {title}", values)
            if metric == "rate":
                ax.legend(fontsize=6.5, loc="upper left", bbox_to_anchor=(1.01, 1.0),
                          ncol=1 if len(series) <= 14 else 2)
        if not rate_names:   # the phase times of the instance run most often
            ax = axes[row][1]
            phases = sorted({k for r in rs for k in r["counters"]
                             if k.endswith("_ms") or k.endswith("_ms_per_step")})
            counts = {}
            for r in rs:
                counts[r["benchmark"]] = counts.get(r["benchmark"], 0) + 1
            if not phases or not counts:
                ax.axis("off")
                continue
            bench = sorted(counts, key=lambda b: (-counts[b], natural_key(b)))[0]
            phase_colours, values = plt.get_cmap("tab10"), []
            for (b, device, precision), items in series.items():
                if b != bench:
                    continue
                for j, phase in enumerate(phases):
                    values += draw(ax, items, phase, phase_colours(j % 10), device,
                                   f"{phase} · {_short_device(device)}")
            finish(ax, f"{bench}: phase times, ms a step (not flagged)", values)
            ax.set_yscale("log")
            ax.yaxis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
            ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: fmt_axis(v)))
            ax.yaxis.set_minor_formatter(NullFormatter())
            ax.legend(fontsize=6.5, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.suptitle(f"Benchmark results over runs; red rings: a change above {threshold * 100:g} % "
                 "from the run before on the same card model", fontsize=12)
    fig.tight_layout(rect=(0, 0, 1, 0.985))
    fig.savefig(path, dpi=90, metadata={"Software": None})
    plt.close(fig)


def _short_device(device):
    """NVIDIA H100 80GB HBM3 -> H100; CPU epyc-2core -> CPU."""
    if device.startswith("CPU "):
        return "CPU"
    m = re.search(r"\b([A-Z]{1,3}\d{2,4}[A-Z]?)\b", device)
    return m.group(1) if m else device


# --------------------------------------------------------------------------- command line
def shown_path(path):
    """A path as the table names it: relative to the working directory when under it."""
    absolute = os.path.abspath(path)
    rel = os.path.relpath(absolute, os.getcwd())
    return (rel if not rel.startswith("..") else absolute).replace(os.sep, "/")


def default_results():
    return os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "results")


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="track_results.py",
        description="Benchmark results over runs: table, CSV and plot; flags changes above "
                    "the threshold between consecutive runs of one benchmark on one card model.")
    parser.add_argument("--results", default=None,
                        help="folder of Google Benchmark JSON files (default: benchmarks/results)")
    parser.add_argument("--out", default=None,
                        help="where tracking.md, tracking.csv and tracking.png go "
                             "(default: RESULTS/tracking)")
    parser.add_argument("--threshold", type=float, default=DEFAULT_THRESHOLD,
                        help="relative change flagged when above it (default 0.05 = 5 %%)")
    parser.add_argument("--fail-on-change", nargs="?", const="any", choices=("any", "latest"),
                        default=None,
                        help="exit 1 when a change was flagged (any: anywhere; latest: in the "
                             "newest run on a card model, against the run before it on that "
                             "card); off by default")
    parser.add_argument("--no-plot", action="store_true", help="no PNG (no matplotlib needed)")
    parser.add_argument("--quiet", action="store_true", help="do not print the table")
    args = parser.parse_args(argv)
    if not (0 < args.threshold < 1):
        parser.error(f"--threshold {args.threshold}: a fraction between 0 and 1 (0.05 for 5 %)")
    results = args.results or default_results()
    if not os.path.isdir(results):
        print(f"track_results.py: error: {results}: no such folder", file=sys.stderr)
        return 2
    out_dir = args.out or os.path.join(results, OUTPUT_DIR_NAME)
    data = collect(results)
    if not data["records"]:
        print(f"track_results.py: error: no Google Benchmark result under {results}", file=sys.stderr)
        for s in data["skipped"]:
            print(f"  skipped {s}", file=sys.stderr)
        return 2
    flagged = compute_changes(data["records"], args.threshold)
    markdown = render_markdown(data, flagged, args.threshold, shown_path(results))
    os.makedirs(out_dir, exist_ok=True)
    written = []
    path = os.path.join(out_dir, "tracking.md")
    with open(path, "w", encoding="utf-8") as f:
        f.write(markdown)
    written.append(path)
    path = os.path.join(out_dir, "tracking.csv")
    write_csv(path, data["records"])
    written.append(path)
    if not args.no_plot:
        path = os.path.join(out_dir, "tracking.png")
        try:
            plot(path, data, args.threshold)
        except ImportError as e:
            print(f"track_results.py: error: no plot: {e} (Debian: python3-matplotlib; "
                  f"/usr/bin/python3 has it; or --no-plot); wrote "
                  + ", ".join(shown_path(p) for p in written), file=sys.stderr)
            return 2
        written.append(path)
    if not args.quiet:
        sys.stdout.write(markdown)
    latest = [r for r in flagged if r["latest"]]
    print(f"track_results.py: {len(data['records'])} benchmark results in {len(data['files'])} "
          f"files, {len(data['skipped'])} skipped; {len(flagged)} changes above "
          f"{args.threshold * 100:g} % ({len(latest)} into the newest run on their card); wrote "
          + ", ".join(shown_path(p) for p in written))
    if args.fail_on_change == "any" and flagged:
        return 1
    if args.fail_on_change == "latest" and latest:
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
