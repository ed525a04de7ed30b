#!/usr/bin/env python3
"""Scenario / oracle CPU of `irslam run W --seed 1 --duration 600 --estimator fej
--association A --out DIR` (user + sys from /usr/bin/time, outputs written) for every shipped
world, for one or more irslam builds, rounds alternating the builds and the associations;
prints a Markdown table of the medians and the load average seen.

  bench/scenario_oracle_cpu.py [--rounds 3] [--worlds a,b] LABEL=IRSLAM [LABEL=IRSLAM ...]
"""
import argparse
import glob
import os
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def cpu_seconds(irslam, world, association, out_dir):
    cmd = ["/usr/bin/time", "-f", "%U %S", irslam, "run", world, "--seed", "1", "--duration",
           "600", "--estimator", "fej", "--association", association, "--out", out_dir]
    done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                          check=True)
    user, system = done.stderr.strip().splitlines()[-1].split()
    return float(user) + float(system)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--worlds", default="", help="comma-separated names (default: all)")
    parser.add_argument("builds", nargs="+", help="LABEL=path/to/irslam")
    args = parser.parse_args()
    builds = []
    for b in args.builds:
        if "=" not in b:
            parser.error(f"expected LABEL=IRSLAM, got {b}")
        label, path = b.split("=", 1)
        builds.append((label, path))
    worlds = sorted(glob.glob(os.path.join(ROOT, "worlds", "*.json"))) + sorted(
        glob.glob(os.path.join(ROOT, "worlds", "apartments", "*.json")))
    if args.worlds:
        wanted = set(args.worlds.split(","))
        worlds = [w for w in worlds if os.path.basename(w)[:-5] in wanted]
    cpu = {}  # (world, label, association) -> [s]
    loads = []
    with tempfile.TemporaryDirectory() as tmp:
        n = 0
        for r in range(args.rounds):
            loads.append(os.getloadavg()[0])
            order = builds if r % 2 == 0 else builds[::-1]
            for w in worlds:
                for label, path in order:
                    for association in ("oracle", "scenario") if r % 2 == 0 else ("scenario", "oracle"):
                        n += 1
                        out = os.path.join(tmp, str(n))
                        cpu.setdefault((w, label, association), []).append(
                            cpu_seconds(path, w, association, out))
            print(f"round {r + 1} done, load {os.getloadavg()[0]:.1f}", file=sys.stderr)
        loads.append(os.getloadavg()[0])
    print(f"load average (1 min) over the rounds: {min(loads):.1f}-{max(loads):.1f}")
    print("| world | " + " | ".join(f"{label}: scenario / oracle CPU s" for label, _ in builds) + " |")
    print("|---|" + "---|" * len(builds))
    for w in worlds:
        cells = []
        for label, _ in builds:
            s = statistics.median(cpu[(w, label, "scenario")])
            o = statistics.median(cpu[(w, label, "oracle")])
            cells.append(f"{s:.2f} / {o:.2f} = {s / o:.2f}")
        print(f"| {os.path.basename(w)[:-5]} | " + " | ".join(cells) + " |")
    for w in worlds:
        for label, _ in builds:
            for a in ("scenario", "oracle"):
                print(f"# {os.path.basename(w)[:-5]} {label} {a}: " +
                      " ".join(f"{v:.2f}" for v in cpu[(w, label, a)]))


if __name__ == "__main__":
    main()
