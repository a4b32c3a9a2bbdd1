# SPDX-License-Identifier: MIT
"""Locomotion against bus loss and latency, in process: lateral undulation
with the 0 -> 45 deg heading step (70 s), the loop closed through the bus
codecs (snakesim --bus-quantize) with seeded frame loss and one-way latency
in both directions (--bus-loss, --bus-latency-ms), three seeds per cell.
Prints the table of final heading error (last-10-s mean) and forward speed,
writes JSON; docs/bus.md quotes it. The same faults over real vcan with the
bridge: the vcan suite's bus cases.

    python bench/can/bus_sweep.py --snakesim build/bin/snakesim --out DIR
"""
import argparse
import json
import pathlib
import subprocess
import tempfile

from snaketools.analysis import metrics, reading

LOSS = (0, 1, 5, 20, 50, 80, 90, 95)
LAT = (0, 5, 20, 50, 200, 500)


def one(sim, loss, lat, seed, extra):
    with tempfile.TemporaryDirectory() as d:
        csv = pathlib.Path(d) / "run.csv"
        cmd = [sim, "--scenario", "lateral-undulation", "--bus-quantize", "--bus-loss", str(loss),
               "--bus-latency-ms", str(lat), "--bus-seed", str(seed), "--csv", str(csv), "--quiet"] + extra
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            return {"ok": False, "rc": r.returncode, "err": r.stderr.strip()}
        m = metrics.analyze(reading.load_run(str(csv)))
        return {"ok": True, "final_heading_error_deg": m["final_heading"]["error_deg"],
                "forward_speed_mps": m["forward_speed_mps"]}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--snakesim", default="build/bin/snakesim")
    ap.add_argument("--out", default="build/bus-sweep")
    ap.add_argument("--seeds", type=int, default=3)
    a = ap.parse_args()
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for loss in LOSS:
        for lat in LAT:
            runs = [one(a.snakesim, loss, lat, s + 1, []) for s in range(a.seeds)]
            ok = [r for r in runs if r["ok"]]
            err = [r["final_heading_error_deg"] for r in ok]
            spd = [r["forward_speed_mps"] for r in ok]
            rows.append({"loss_pct": loss, "latency_ms": lat, "runs": len(runs), "ok": len(ok),
                         "heading_error_deg_worst": max(err, key=abs) if err else None,
                         "heading_error_deg_mean": sum(err) / len(err) if err else None,
                         "forward_speed_mps_mean": sum(spd) / len(spd) if spd else None})
    (out / "bus_sweep.json").write_text(json.dumps(rows, indent=1))
    print("loss %  latency ms  heading error (mean / worst of seeds)  forward speed m/s")
    for r in rows:
        if r["ok"]:
            print(f"{r['loss_pct']:>6} {r['latency_ms']:>11} {r['heading_error_deg_mean']:>+13.1f} / "
                  f"{r['heading_error_deg_worst']:>+6.1f} deg {r['forward_speed_mps_mean']:>18.3f}")
        else:
            print(f"{r['loss_pct']:>6} {r['latency_ms']:>11}   failed ({r['runs'] - r['ok']} of {r['runs']} runs)")


if __name__ == "__main__":
    main()
