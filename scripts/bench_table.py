#!/usr/bin/env python3
"""Regenerates the summary table of docs/benchmarks.md from the benchmarks in tests/bench/.

Usage: python3 scripts/bench_table.py [BUILD_DIR]   (default build/; Release, benchmarks built)

Each benchmark binary runs once with --benchmark_repetitions=5 and random interleaving, and
each figure is the median over the repetitions (CPU time, or the benchmark's manual time
where it sets one, or a counter). The table between the BENCH-TABLE markers is replaced; the
rest of the page is left alone.
"""
import json
import math
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
DOC = os.path.join(ROOT, "docs", "benchmarks.md")
REPS = 5

# (metric, binary, benchmark name, field, unit, goal, paper figure). field: "time" (the
# reported time, which is the manual time for UseManualTime benchmarks, else CPU time), or a
# counter name; a callable field computes from the medians of the binary's run.
def growth(med, a, b):
    return math.log(med[b]["time"] / med[a]["time"]) / math.log(4)

def spread(med, names, field):
    values = [med[n][field] for n in names]
    return "%.3g-%.3g" % (min(values), max(values))

METRICS = [
    ("C4 smoothing, 40 segments (interior point)", "bench_smoothing", "BM_SmoothPortals/40", "time", "ms", "<= 3 ms", "58-78 ms"),
    ("C4 smoothing, 40 segments / closed form, same run", "bench_smoothing", "BM_SmoothPortals/40", "ratio_to_closed_form", "x", "<= 20x", "-"),
    ("C4 smoothing growth, 40 -> 160 segments (exponent)", "bench_smoothing",
     lambda med: growth(med, "BM_SmoothPortals/40", "BM_SmoothPortals/160"), None, "", "<= 1.2", "-"),
    ("C4 smoothing, 40 segments (Ipopt, reference)", "bench_smoothing", "BM_SmoothPortalsIpopt/40", "time", "ms", "-", "58-78 ms"),
    ("C4 smoothing, 160 segments (interior point)", "bench_smoothing", "BM_SmoothPortals/160", "time", "ms", "-", "-"),
    ("Roadmap build, bench_high_30x30x5 (wall, 2 threads, shared machine)", "bench_planning", "BM_RoadmapBuild/3", "real_time", "s", "<= 1 s", "-"),
    ("Roadmap build, bench_high_30x30x5 (CPU, all threads)", "bench_planning", "BM_RoadmapBuild/3", "cpu_s", "s", "-", "-"),
    ("Roadmap build CPU per sphere, 4 paper scenes (min-max)", "bench_planning",
     lambda med: spread(med, ["BM_RoadmapBuild/%d" % i for i in range(4)], "cpu_ms_per_sphere"), None, "ms", "flat", "-"),
    ("Visibility row traced on first use, 5221 spheres", "bench_planning", "BM_RoadmapBuild/3", "row_ms", "ms", "-", "-"),
    ("Framing plan, viewpoint change, 22k roadmap (mean)", "bench_planning", "BM_Framing/tau/3", "time", "ms", "-", "55-69 ms"),
    ("Framing plan, random set, 22k roadmap, p50", "bench_planning", "BM_Framing/random_tau/3", "p50_ms", "ms", "-", "55-69 ms"),
    ("Framing plan, random set, 22k roadmap, p99", "bench_planning", "BM_Framing/random_tau/3", "p99_ms", "ms", "<= 5 ms", "55-69 ms"),
    ("Framing plan, random set, 22k roadmap, max", "bench_planning", "BM_Framing/random_tau/3", "max_ms", "ms", "-", "-"),
    ("Sketch plan, 22k roadmap, p50", "bench_planning", "BM_Sketch/3", "p50_ms", "ms", "-", "98 ms"),
    ("Sketch plan, 22k roadmap, p99", "bench_planning", "BM_Sketch/3", "p99_ms", "ms", "<= 10 ms", "-"),
    ("Initial assignment, 4 drones", "bench_coordination", "BM_InitialAssignment/4", "time", "ms", "<= 50 ms", "980 ms"),
    ("Local repair of a frame, 4 drones", "bench_coordination", "BM_RepairMovedFrame/4", "time", "ms", "<= 0.5 ms", "-"),
    ("dc_step, 4 walking drones, p90 (planning on workers, the default)", "bench_coordination", "BM_DirectorStep/1/1/0", "frame_p90_ms", "ms", "<= 1 ms", "-"),
]

# Run names may go on past the argument (/manual_time, /iterations:1), hence (/|$).
FILTERS = {
    "bench_smoothing": "BM_SmoothPortals(Ipopt)?/(40|160)(/|$)",
    "bench_planning": "BM_(Framing/(tau|random_tau)|Sketch)/3(/|$)|BM_RoadmapBuild/[0-3](/|$)",
    "bench_coordination": "BM_(InitialAssignment|RepairMovedFrame)/4(/|$)|BM_DirectorStep/1/1/0(/|$)",
}


def run(build, binary):
    exe = os.path.join(build, "tests", "bench", binary)
    out = subprocess.run([exe, "--benchmark_filter=" + FILTERS[binary], "--benchmark_repetitions=%d" % REPS,
                          "--benchmark_enable_random_interleaving=true", "--benchmark_report_aggregates_only=true",
                          "--benchmark_format=json"], check=True, capture_output=True, text=True).stdout
    medians = {}
    for b in json.loads(out)["benchmarks"]:
        if b.get("aggregate_name") != "median":
            continue
        name = b["run_name"]
        scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b["time_unit"]]
        m = dict(b)
        manual = "manual_time" in name
        m["time"] = (b["real_time"] if manual else b["cpu_time"]) * scale
        m["real_time"] = b["real_time"] * scale
        medians[re.sub(r"/manual_time$|/process_time$|/iterations:\d+", "", name)] = m
    return medians


def fmt(v):
    return v if isinstance(v, str) else "%.3g" % v


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build")
    results = {binary: run(build, binary) for binary in FILTERS}
    rows = ["| metric | figure | goal | paper |", "|---|---:|---|---|"]
    for metric, binary, name, field, unit, goal, paper in METRICS:
        med = results[binary]
        if callable(name):
            value = name(med)
        else:
            m = med[name]
            value = m[field] if field in ("time", "real_time") else m[field]
            if field == "real_time" and unit == "s":
                value /= 1e3
        rows.append("| %s | %s %s | %s | %s |" % (metric, fmt(value), unit, goal, paper))
    table = "\n".join(rows)
    text = open(DOC).read()
    begin, end = "<!-- BENCH-TABLE begin", "<!-- BENCH-TABLE end -->"
    a, b = text.index(begin), text.index(end)
    a = text.index("\n", a) + 1
    open(DOC, "w").write(text[:a] + table + "\n" + text[b:])
    print(table)


if __name__ == "__main__":
    main()
