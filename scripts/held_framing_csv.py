#!/usr/bin/env python3
"""Held-framing statistics from a run's trajectory CSVs, for builds whose report.json has
none (main before issue 13). The rule is the host's (host/src/held_framing.hpp): framing-mode
ticks whose request (mode, role, slave framing, or a timeline request to that drone) has been
active >= settle seconds; ticks where the safety layer acted are not separable from the CSV
(it has no safety flags), so none are left out.

    python3 scripts/held_framing_csv.py SCENARIO.json OUT_DIR [--settle 3]
"""
import csv, json, os, sys


def held_args(argv):
    """SCENARIO.json OUT_DIR [--settle S] -> (settle, scenario, out, request times per drone)."""
    args = list(argv)
    settle = 3.0
    if "--settle" in args:
        i = args.index("--settle")
        settle = float(args[i + 1])
        del args[i:i + 2]
    scenario, out = args
    sc = json.load(open(scenario))
    first = sc["drones"][0]["name"]
    events = {}
    for e in sc.get("timeline", []):
        if "framing" in e or "sketch" in e or "hold" in e:
            events.setdefault(e.get("drone", first), []).append(e["t"])
    return settle, sc, out, events


def main():
    settle, sc, out, events = held_args(sys.argv[1:])
    for d in sc["drones"]:
        name = d["name"]
        path = os.path.join(out, name + "_trajectory.csv")
        rows = list(csv.DictReader(open(path)))
        times = sorted(events.get(name, []))
        key, since = None, 0.0
        held = []
        for r in rows:
            t = float(r["t"])
            nreq = sum(1 for x in times if x <= t + 1e-9)
            k = (r["mode"], r["role"], r["framing"], nreq)
            if k != key:
                key, since = k, t
            if r["mode"] != "framing" or t - since < settle:
                continue
            held.append(float(r["err_position"]))
        n = len(held)
        if n == 0:
            print(f"{name}: 0 held ticks")
            continue
        w1 = sum(v <= 0.1 for v in held) / n
        w05 = sum(v <= 0.05 for v in held) / n
        print(f"{name}: {n} held ticks, position {100*w1:.0f}% within 0.1 ({100*w05:.0f}% within 0.05), mean {sum(held)/n:.3f}")


if __name__ == "__main__":
    main()
