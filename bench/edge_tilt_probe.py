"""The edge-tilt estimator against MuJoCo truth: boxes tumbled onto their side by two
probe hands (``csgc.benchkit.probe_tumble``), hidden mass and COM height drawn per seed
from issue 12's ranges (15-30 kg, 0.2-0.4 m), yaw from -90..90 deg.

    python bench/edge_tilt_probe.py --seeds 0..3 [--json]

Prints per seed the truth, the estimates and their errors: mass, COM height, tipping
angle, and the rise and landing times against the true ones (the box's tilt passing
0.1 deg and 89.5 deg). About 5 s of CPU per seed.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", default="0..3", help="A..B (inclusive)")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    import warnings

    warnings.filterwarnings("ignore")
    from csgc.benchkit.probe_tumble import tumble_with_probes

    a, _, b = args.seeds.partition("..")
    rows = []
    for seed in range(int(a), int(b or a) + 1):
        rng = np.random.default_rng(seed)
        mass, com_z, yaw = rng.uniform(15.0, 30.0), rng.uniform(0.2, 0.4), rng.uniform(-90, 90)
        r, t_rise, t_land, truth = tumble_with_probes(mass, com_z, yaw)
        rows.append({
            "seed": seed, "mass_kg": mass, "com_height_m": com_z, "yaw_deg": yaw,
            "mass_est_kg": r["mass_kg"], "com_height_est_m": r["com_height_m"],
            "tipping_deg": math.degrees(math.atan2(0.2, com_z)),
            "tipping_est_deg": r["tipping_angle_deg"],
            "rise_s": t_rise, "rise_est_s": r["rise_time_s"],
            "landing_s": t_land, "landing_est_s": r["landing_time_s"]})
    if args.json:
        for row in rows:
            print(json.dumps(row))
        return 0
    print("seed  mass kg (est, err)       COM height m (est, err)   tipping deg (est)   rise s (est)   landing s (est)")
    for r in rows:
        print(f"{r['seed']:4d}  {r['mass_kg']:5.2f} ({r['mass_est_kg']:5.2f}, "
              f"{100 * (r['mass_est_kg'] / r['mass_kg'] - 1):+.1f} %)   "
              f"{r['com_height_m']:.3f} ({r['com_height_est_m']:.3f}, "
              f"{100 * (r['com_height_est_m'] / r['com_height_m'] - 1):+.1f} %)   "
              f"{r['tipping_deg']:5.2f} ({r['tipping_est_deg']:5.2f})      "
              f"{r['rise_s']:.2f} ({r['rise_est_s']:.2f})    {r['landing_s']:.2f} ({r['landing_est_s']:.2f})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
