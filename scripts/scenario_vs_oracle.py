#!/usr/bin/env python3
"""Scenario association against the oracle on the same runs, over many seeds.

For each world and seed, runs `irslam run` twice with --estimator (FEJ by default; oracle and scenario association,
everything else equal) and prints, per world, the issue-5 quantities per seed and their
medians: position ATE of both modes, their ratio, walls found / seen, spurious walls,
corners with the right type / found, and the worst wall angle error. The figure the README
quotes comes from

    scripts/scenario_vs_oracle.py --seeds 1-12

Usage: scenario_vs_oracle.py [--irslam build/apps/irslam] [--worlds rectangle,l_room,...]
                             [--seeds 1-12] [--duration 600] [--jobs 2] [--out DIR]
                             [--run-args ARG ...]
"""

import argparse
import concurrent.futures
import contextlib
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile


def parse_seeds(text):
    seeds = []
    for part in text.split(","):
        if "-" in part:
            lo, hi = part.split("-", 1)
            seeds.extend(range(int(lo), int(hi) + 1))
        else:
            seeds.append(int(part))
    return seeds


def run_one(args, world, seed, association, out_root):
    out = os.path.join(out_root, f"{world}_{association}_{seed}")
    cmd = [args.irslam, "run", os.path.join(args.world_dir, world + ".json"),
           "--seed", str(seed), "--duration", str(args.duration), "--estimator", args.estimator,
           "--association", association, "--out", out, "--overwrite", "-q"] + args.run_args
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({done.returncode}): {done.stderr.strip()}")
    with open(os.path.join(out, "metrics.json"), encoding="utf-8") as f:
        return json.load(f)["slam"]


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--irslam", default=os.path.join(root, "build", "apps", "irslam"))
    p.add_argument("--world-dir", default=os.path.join(root, "worlds"))
    p.add_argument("--worlds", default="rectangle,l_room,furniture_room")
    p.add_argument("--seeds", default="1-12")
    p.add_argument("--duration", type=float, default=600.0)
    p.add_argument("--estimator", default="fej", help="ekf, fej or oc (default fej)")
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--out", default=None, help="keep the runs here (default: a temp dir)")
    p.add_argument("--run-args", nargs=argparse.REMAINDER, default=[],
                   help="passed on to every `irslam run` (e.g. --run-args --model-spot)")
    args = p.parse_args()
    if not os.access(args.irslam, os.X_OK):
        print(f"scenario_vs_oracle: {args.irslam}: not an executable (run `make build`)",
              file=sys.stderr)
        return 2
    try:
        seeds = parse_seeds(args.seeds)
    except ValueError:
        print(f"scenario_vs_oracle: --seeds {args.seeds!r}: expected e.g. 1-12 or 1,3,5",
              file=sys.stderr)
        return 2
    worlds = args.worlds.split(",")
    # The runs' folders are removed at the end unless --out asked for them.
    with contextlib.ExitStack() as stack:
        out_root = args.out or stack.enter_context(
            tempfile.TemporaryDirectory(prefix="scenario_vs_oracle_"))
        jobs = {}
        with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
            for w in worlds:
                for s in seeds:
                    for a in ("oracle", "scenario"):
                        jobs[(w, s, a)] = pool.submit(run_one, args, w, s, a, out_root)
            try:
                results = {k: f.result() for k, f in jobs.items()}
            except RuntimeError as e:
                print(f"scenario_vs_oracle: {e}", file=sys.stderr)
                return 1
    print(f"{args.estimator.upper()}, {args.duration:g} s, seeds {args.seeds}, "
          f"{' '.join(args.run_args) or 'default options (vacuum controller)'}; ATE in cm")
    for w in worlds:
        print(f"\n{w}")
        print(" seed  oracle  scenario  ratio  walls   spur  corners  worst wall angle")
        ratios, ate_o, ate_s, passes = [], [], [], 0
        for s in seeds:
            o, c = results[(w, s, "oracle")], results[(w, s, "scenario")]
            m = c["map"]
            ratio = c["ate_rmse_m"] / o["ate_rmse_m"]
            ratios.append(ratio)
            ate_o.append(100 * o["ate_rmse_m"])
            ate_s.append(100 * c["ate_rmse_m"])
            ok = (m["walls_found"] >= 0.9 * m["walls_seen"] and
                  m["walls_spurious"] <= 0.1 * m["walls_found"] and
                  m["corners_type_correct"] >= 0.9 * m["corners_found"] and
                  c["ate_rmse_m"] <= 0.05 and ratio <= 2.0)
            passes += ok
            print(f" {s:4d}  {ate_o[-1]:6.2f}  {ate_s[-1]:8.2f}  {ratio:5.2f}  "
                  f"{m['walls_found']:2d}/{m['walls_seen']:<2d}  {m['walls_spurious']:4d}  "
                  f"{m['corners_type_correct']:3d}/{m['corners_found']:<3d}  "
                  f"{math.degrees(m['wall_angle_max_rad']):6.2f} deg  {'' if ok else 'misses'}")
        print(f" median {statistics.median(ate_o):6.2f}  {statistics.median(ate_s):8.2f}  "
              f"{statistics.median(ratios):5.2f}   every issue-5 bound met on {passes}/{len(seeds)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
