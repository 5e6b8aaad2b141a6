#!/usr/bin/env python3
"""`make scenarios`: runs `pmpc scenario NAME --seed S` for every scenario and seed and prints a
table of the figures (the JSON object on the last stdout line of each run). Exit status 0 when
every run passed, 1 otherwise. The JSON lines are also written to --jsonl."""

import argparse
import json
import struct
import subprocess
import sys
import time
import zlib

SCENARIOS = ["flat", "soft_ground", "stepping_stones", "stairs", "gaps", "box",
             "obstacle_course", "push", "mass_error", "png", "stand"]
# Scenarios without anything random in their terrain run once (seed 0) unless --all-seeds.
SEEDED = {"stepping_stones", "obstacle_course"}
# The other gaits (`--gait`, locomotion::gaitNames()), each on the flat scenario; trot is the
# flat row itself.
GAITS = ["pace", "dynamic_walk", "static_walk", "flying_trot", "gallop"]


PNG_TERRAIN = "/tmp/pmpc_scenario_steps.png"


def write_steps_png(path, resolution=0.04, length=10.0, width=4.0):
    """8-bit gray heightmap (grid_map convention: rows along x, row 0 at +x; columns along y):
    flat for 1.5 m ahead of the centre, then 10 cm steps every 0.8 m (height scale 1 m)."""
    rows, cols = int(length / resolution), int(width / resolution)
    raw = b""
    for row in range(rows):
        x = (rows / 2 - row - 0.5) * resolution
        step = 0 if x < 1.5 else 1 + int((x - 1.5) / 0.8)
        gray = min(255, round(step * 25.5))
        raw += b"\x00" + bytes([gray]) * cols
    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data
                + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))
    with open(path, "wb") as out:
        out.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", cols, rows, 8, 0, 0, 0, 0))
                  + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def run(pmpc, name, seed, extra, timeout, gait=None):
    command = [pmpc, "scenario", name, "--seed", str(seed)] + extra
    if gait:
        command += ["--gait", gait]
    if name == "png":
        write_steps_png(PNG_TERRAIN)
        command += ["--terrain-png", PNG_TERRAIN, "--distance", "3.5"]
    start = time.time()
    try:
        proc = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                              timeout=timeout)
    except subprocess.TimeoutExpired:
        return {"scenario": name, "seed": seed, "error": "timeout"}, -1, time.time() - start
    lines = [line for line in proc.stdout.splitlines() if line.strip()]
    try:
        result = json.loads(lines[-1]) if lines else {}
    except json.JSONDecodeError:
        result = {}
    if not result:
        message = proc.stderr.strip().splitlines()
        result = {"scenario": name, "seed": seed,
                  "error": message[-1] if message else "no output"}
    return result, proc.returncode, time.time() - start


def fmt(value, spec):
    if value is None:
        return "-"
    try:
        return format(value, spec)
    except (TypeError, ValueError):
        return str(value)


def fell_column(result):
    """'False', or the simulated time of the fall [s]."""
    if result.get("fell") and result.get("fell_at_s") is not None:
        return f"{result['fell_at_s']:.1f}s"
    return str(result.get("fell", "-"))


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--pmpc", default="install/perceptive_mpc/lib/perceptive_mpc/pmpc")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--scenarios", nargs="+", default=SCENARIOS)
    parser.add_argument("--gaits", nargs="*", default=GAITS,
                        help="extra runs of the flat scenario with these gaits (none: --gaits)")
    parser.add_argument("--all-seeds", action="store_true",
                        help="run every scenario for every seed (not only the seeded terrains)")
    parser.add_argument("--timeout", type=float, default=1800.0, help="per run [s]")
    parser.add_argument("--jsonl", default="scenarios.jsonl")
    parser.add_argument("extra", nargs="*", help="extra flags for every run (after --)")
    args = parser.parse_args()

    try:
        commit = subprocess.run(["git", "-C", sys.path[0], "describe", "--always", "--dirty"],
                                stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True,
                                check=False).stdout.strip()
    except OSError:
        commit = ""
    print(f"pmpc scenario table: {args.pmpc} at commit {commit or 'unknown'}, "
          f"seeds {' '.join(map(str, args.seeds))}", flush=True)
    runs = []
    for name in args.scenarios:
        seeds = args.seeds if (args.all_seeds or name in SEEDED) else args.seeds[:1]
        runs += [(name, seed, None) for seed in seeds]
    runs += [("flat", args.seeds[0], gait) for gait in args.gaits]
    header = (f"{'scenario':<18} {'seed':>4} {'exit':>4} {'pass':>5} {'fell':>5} "
              f"{'dist/goal m':>12} {'steps':>5} {'miss':>4} {'knee cm':>7} "
              f"{'mpc med/p99 ms':>15} {'rtf':>6} {'wall s':>6}  notes")
    print(header)
    print("-" * len(header))
    failures = 0
    with open(args.jsonl, "w") as out:
        for name, seed, gait in runs:
            result, code, wall = run(args.pmpc, name, seed, args.extra, args.timeout, gait)
            label = f"{name}/{gait}" if gait else name
            out.write(json.dumps(result) + "\n")
            out.flush()
            ok = code == 0
            failures += 0 if ok else 1
            mpc = result.get("timing", {}).get("mpc_update", {})
            notes = result.get("error", "") or ",".join(result.get("fail_reasons", []))
            knee = result.get("max_knee_penetration_m")
            print(f"{label:<18} {seed:>4} {code:>4} {str(result.get('pass', '-')):>5} "
                  f"{fell_column(result):>5} "
                  f"{fmt(result.get('distance_m'), '.2f'):>5}/"
                  f"{fmt(result.get('goal_distance_m'), '.2f'):<6} "
                  f"{fmt(result.get('steps'), 'd'):>5} {fmt(result.get('missteps'), 'd'):>4} "
                  f"{fmt(None if knee is None else 100 * knee, '.1f'):>7} "
                  f"{fmt(mpc.get('median_ms'), '.1f'):>7}/{fmt(mpc.get('p99_ms'), '.1f'):<7} "
                  f"{fmt(result.get('realtime_factor'), '.2f'):>6} {wall:>6.0f}  {notes}",
                  flush=True)
    print(f"{failures} of the runs failed" if failures else "all runs passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
