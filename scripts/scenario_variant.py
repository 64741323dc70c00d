#!/usr/bin/env python3
"""A shipped scenario rewritten for a measurement (docs/benchmarks.md, "Held framing"): paths
made absolute so the copy runs from anywhere, view_tolerance TOL added to every framing request
that has none (negative: left alone), and director.anticipation_horizon ANT (negative: none), and optionally the actors' motion replaced
(MOTION, for measuring on a motion nothing was tuned on):
  swap     the two first actors exchange their motion (BVH clips or waypoints), offsets kept;
  zigzag   two waypoint walkers side by side (1.2 m apart) zigzag across the studio at
           1.0 m/s with 90-degree turns, pausing 1 s at two corners.

    python3 scripts/scenario_variant.py NAME TOL ANT OUT.json [MOTION]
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
    motion = sys.argv[5] if len(sys.argv) > 5 else ""
    ts = sc.get("targets", [])
    if motion == "swap" and len(ts) >= 2:
        a, b = ts[0], ts[1]
        keep = ("name", "offset")
        ma = {k: v for k, v in a.items() if k not in keep}
        mb = {k: v for k, v in b.items() if k not in keep}
        for t, m in ((a, mb), (b, ma)):
            for k in [k for k in t if k not in keep]:
                del t[k]
            t.update(m)
            if "waypoints" in t:
                t.pop("offset", None)
    elif motion == "zigzag" and len(ts) >= 2:
        corners = [(4.0, 5.0), (8.0, 5.0), (8.0, 8.0), (11.0, 8.0), (11.0, 5.5), (6.0, 5.5)]
        for i, t in enumerate(ts[:2]):
            dy = 0.6 if i == 0 else -0.6
            z = 1.7 if i == 0 else 1.6
            w = [{"p": [corners[0][0], corners[0][1] + dy, z], "t": 0}, {"p": [corners[0][0], corners[0][1] + dy, z], "t": 1.0}]
            now = 1.0
            for k, (x, y) in enumerate(corners[1:], 1):
                px, py = corners[k - 1]
                now += ((x - px) ** 2 + (y - py) ** 2) ** 0.5 / 1.0
                w.append({"p": [x, y + dy, z], "t": round(now, 3)})
                if k in (2, 4):
                    now += 1.0
                    w.append({"p": [x, y + dy, z], "t": round(now, 3)})
            name = t["name"]
            t.clear()
            t.update({"name": name, "waypoints": w})
    elif motion:
        sys.exit("unknown MOTION " + motion)
    json.dump(sc, open(out, "w"), indent=1)


if __name__ == "__main__":
    main()
