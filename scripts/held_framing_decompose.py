#!/usr/bin/env python3
"""Where the held-framing screen-position error of a run comes from (issue 13), per drone,
from its trajectory CSVs. Held ticks follow host/src/held_framing.hpp (framing mode, the
request active >= settle seconds; the request changes with mode, role, slave framing or a
timeline request to the drone); ticks where the safety layer acted (safety_flags, this tick or
within 1 s before) are counted apart, as in report.json.

Per held tick the error err_position (the flown camera: actual position, yaw and gimbal tilt,
zero roll) splits into
  aim       = err_position - orientation_residual: the yaw / gimbal lagging the exact zero-roll
              orientation at the drone's actual position (roll is never in the shot: the
              camera is gimbal-stabilised, so no roll term appears);
  position  = orientation_residual - framing_best_residual: the drone not at the viewpoint
              that realises the composition (lag behind the moving viewpoint, a plan still
              flying, a viewpoint the planner could not reach);
  request   = framing_best_residual: the best the zero-roll camera can do at the chosen
              viewpoint (infeasible requests: nonzero even with the drone in place).
orientation_residual and framing_best_residual are the orientation solver's mean distance,
err_position the framing metric's (the same distance over sqrt 2, so 2 is opposite corners):
the script divides the former by sqrt 2 first. It prints the means, the largest error, the share of ticks over 0.1 and, for those, which part was the largest.

    python3 scripts/held_framing_decompose.py SCENARIO.json OUT_DIR [--settle 3]
"""
import csv, json, math, os, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from held_framing_csv import held_args  # noqa: E402

SAFETY_BITS = 1 | 2 | 4  # DC_SAFETY_FILTERED | DODGING | ESCAPING
RECOVERY = 1.0  # s, host kSafetyRecoveryTime


def main():
    settle, sc, out, events = held_args(sys.argv[1:])
    for d in sc["drones"]:
        name = d["name"]
        rows = list(csv.DictReader(open(os.path.join(out, name + "_trajectory.csv"))))
        times = sorted(events.get(name, []))
        key, since, safety_at = None, 0.0, -1e300
        held, safety = [], 0
        for r in rows:
            t = float(r["t"])
            k = (r["mode"], r["role"], r["framing"], sum(1 for x in times if x <= t + 1e-9))
            if k != key:
                key, since = k, t
            if int(r["safety_flags"]) & SAFETY_BITS:
                safety_at = t
            if r["mode"] != "framing" or t - since < settle:
                continue
            if t - safety_at <= RECOVERY:
                safety += 1
                continue
            err = float(r["err_position"])
            res = float(r["orientation_residual"]) / math.sqrt(2)
            best = float(r["framing_best_residual"]) / math.sqrt(2)
            dist = math.dist([float(r[c]) for c in ("x", "y", "z")], [float(r["viewpoint_" + c]) for c in "xyz"])
            held.append({"err": err, "aim": err - res, "position": max(0.0, res - best), "request": best,
                         "dist": dist, "infeasible": r["framing_feasible"] in ("0", "false")})
        n = len(held)
        if n == 0:
            print(f"{name}: 0 held ticks ({safety} safety ticks)")
            continue
        mean = lambda f: sum(h[f] for h in held) / n
        miss = [h for h in held if h["err"] > 0.1]
        blame = {"aim": 0, "position": 0, "request": 0}
        for h in miss:
            blame[max(blame, key=lambda p: h[p])] += 1
        print(f"{name}: {n} held ticks ({safety} safety), {100 * (1 - len(miss) / n):.0f}% within 0.1, mean {mean('err'):.3f} (max {max(h['err'] for h in held):.3f}) = "
              f"aim {mean('aim'):.3f} + position {mean('position'):.3f} + request {mean('request'):.3f}; "
              f"drone-viewpoint {mean('dist'):.2f} m; infeasible {100 * sum(h['infeasible'] for h in held) / n:.0f}%; "
              f"misses by largest part: " + ", ".join(f"{p} {c}" for p, c in blame.items()))


if __name__ == "__main__":
    main()
