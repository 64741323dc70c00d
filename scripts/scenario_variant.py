#!/usr/bin/env python3
"""A shipped scenario rewritten for a measurement (docs/benchmarks.md, "Held framing"): paths
made absolute so the copy runs from anywhere, view_tolerance TOL added to every framing request
that has none (negative: left alone), and director.anticipation_horizon ANT (negative: none).

    python3 scripts/scenario_variant.py NAME TOL ANT OUT.json
    build/host/dronecine-host run OUT.json -o OUT_DIR --quiet
"""
import json, os, sys


def main():
    name, tol, ant, out = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
    d = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "samples", "scenarios")
    sc = json.load(open(os.path.join(d, name + ".json")))
    ab = lambda p: os.path.normpath(os.path.join(d, p))
    sc["scene"]["file"] = ab(sc["scene"]["file"])
    if "framings" in sc:
        sc["framings"] = ab(sc["framings"])
    for t in sc.get("targets", []):
        if "bvh" in t:
            t["bvh"] = ab(t["bvh"])
    rm = sc.setdefault("roadmap", {})
    rm["cache"] = ab(rm["cache"]) if "cache" in rm else sc["scene"]["file"] + ".dcrm"
    for e in sc.get("timeline", []):
        if "framing" in e and tol >= 0:
            e["framing"].setdefault("view_tolerance", tol)
    if ant >= 0:
        sc["director"] = {"anticipation_horizon": ant}
    json.dump(sc, open(out, "w"), indent=1)


if __name__ == "__main__":
    main()
