#!/usr/bin/python3
"""Runs every shipped scenario in lockstep and compares the metrics of two such runs.

  deploy/behaviour.py run OUT [-j N] [--bin DIR] [--only NAME,...]
  deploy/behaviour.py compare BEFORE AFTER [--common]

A refactor that claims to change no behaviour must leave every metric of every
scenario identical in lockstep; only the figures that measure the computer
(wall time, real-time factor, loop round trip) may differ. `compare` prints
each difference and exits 1 if there is one, 2 if a scenario of BEFORE is
missing from AFTER (--common: only the scenarios both have).
"""
import argparse
import concurrent.futures
import json
import os
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
# Figures of the machine, not of the robot: they differ between any two runs.
WALL_CLOCK_KEYS = {"rtf", "wall_time_s", "loop_round_trip_median_us", "loop_round_trip_p99_us"}


def scenarios(config_dir):
    return sorted(p.stem for p in (config_dir / "scenarios").glob("*.yaml"))


def run(args):
    bin_dir = pathlib.Path(args.bin) if args.bin else ROOT / "build" / "bin"
    config_dir = pathlib.Path(os.environ.get("HYQ_CONFIG_DIR", ROOT / "config"))
    names = args.only.split(",") if args.only else scenarios(config_dir)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    def one(index_name):
        index, name = index_name
        cmd = [str(bin_dir / "hyq_scenario"), name, "--lockstep", "--quiet",
               "--domain", str(args.domain + index), "--out", str(out / name)]
        result = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        (out / f"{name}.log").write_text(result.stdout)
        return name, result.returncode

    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        for name, rc in pool.map(one, enumerate(names)):
            print(f"{name:32s} rc {rc}", flush=True)
    return 0


def flatten(value, prefix=""):
    if isinstance(value, dict):
        for key, item in value.items():
            yield from flatten(item, f"{prefix}{key}.")
    elif isinstance(value, list):
        for i, item in enumerate(value):
            yield from flatten(item, f"{prefix}{i}.")
    else:
        yield prefix[:-1], value


def compare(args):
    before, after = pathlib.Path(args.before), pathlib.Path(args.after)
    names = sorted(p.parent.name for p in before.glob("*/metrics.json"))
    if not names:
        print(f"behaviour: no */metrics.json under {before}", file=sys.stderr)
        return 2
    missing, differences, compared = [], 0, 0
    for name in names:
        other = after / name / "metrics.json"
        if not other.exists():
            if not args.common:
                missing.append(name)
            continue
        a = dict(flatten(json.loads((before / name / "metrics.json").read_text())))
        b = dict(flatten(json.loads(other.read_text())))
        for key in sorted(set(a) | set(b)):
            if key.split(".")[-1] in WALL_CLOCK_KEYS:
                continue
            compared += 1
            if a.get(key) != b.get(key):
                differences += 1
                print(f"{name}: {key}: {a.get(key)!r} -> {b.get(key)!r}")
    present = sum(1 for name in names if (after / name / "metrics.json").exists())
    print(f"behaviour: {present} scenarios, {compared} metrics compared, "
          f"{differences} differ, {len(missing)} missing{(': ' + ', '.join(missing)) if missing else ''}")
    if missing:
        return 2
    return 1 if differences else 0


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run")
    r.add_argument("out")
    r.add_argument("-j", "--jobs", type=int, default=2)
    r.add_argument("--bin")
    r.add_argument("--only")
    r.add_argument("--domain", type=int, default=150)
    c = sub.add_parser("compare")
    c.add_argument("before")
    c.add_argument("after")
    c.add_argument("--common", action="store_true")
    args = parser.parse_args()
    return run(args) if args.command == "run" else compare(args)


if __name__ == "__main__":
    sys.exit(main())
