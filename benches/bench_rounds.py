#!/usr/bin/env python3
"""Criterion benches of two builds side by side, in alternating rounds.

A machine of this kind drifts in speed by up to 2x between minutes, so a bench of one build now
and of another build later compares the minutes, not the builds. This script runs the same bench
functions of the builds one after the other, round by round (the order flipping every round), and
prints each function's median time per round, the ratio of each build to the last one round by
round (neighbours in time, so the drift cancels), and the median and range of those ratios.

    python3 benches/bench_rounds.py --against 28de43c            # this checkout / 28de43c
    python3 benches/bench_rounds.py --against 28de43c --bench simulate --filter 'default_3s$' --rounds 12
    python3 benches/bench_rounds.py NEW/deps/simulate-HASH OLD/deps/simulate-HASH   # prebuilt

`--against REV` builds the bench of this checkout and of the git revision REV (a worktree and a
target directory of its own under target/bench-rounds/, kept for the next call: `side_by_side.py`),
then runs them.
Each run gets a criterion home of its own, so neither build's saved baseline is the other's.
Standard library only.
"""

import argparse
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from side_by_side import bench, chosen, spread

UNITS = {"ps": 1e-12, "ns": 1e-9, "µs": 1e-6, "us": 1e-6, "ms": 1e-3, "s": 1.0}
# A function's name may hold spaces (`canonical/workspace n=3 m=4`); criterion prints it before
# `time:` on the same line, or alone on the line before when it is long.
TIME = re.compile(r"^(.*?)\s*time:\s+\[\S+ \S+ (\S+) (\S+) \S+ \S+\]")


def run(binary, args, home):
    """One run of a bench binary: {function: median seconds}."""
    cmd = [binary, "--bench", *args, "--noplot", "--discard-baseline"]
    p = subprocess.run(cmd, capture_output=True, text=True,
                       env={**os.environ, "CRITERION_HOME": str(home)})
    if p.returncode != 0:
        sys.exit(f"{' '.join(cmd)}: exit {p.returncode}: {p.stderr.strip()[-2000:]}")
    out, name = {}, None
    for line in p.stdout.splitlines():
        m = TIME.match(line)
        if m:
            name = m.group(1).strip() or name
            unit = UNITS.get(m.group(3))
            if name is None or unit is None:
                sys.exit(f"{binary}: cannot read the line {line!r}")
            out[name] = float(m.group(2)) * unit
        elif line and not line[0].isspace() and not line.startswith(("Benchmarking", "Found")):
            name = line.strip()
    if not out:
        sys.exit(f"{' '.join(cmd)}: no bench function matched")
    return out


def fmt(seconds):
    """Seconds in the unit criterion would choose."""
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("µs", 1e-6), ("ns", 1e-9)):
        if seconds >= scale:
            return f"{seconds / scale:.4g} {unit}"
    return f"{seconds / 1e-12:.4g} ps"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("binaries", nargs="*", help="prebuilt bench binaries (the last is the baseline)")
    ap.add_argument("--against", metavar="REV", help="build this checkout and REV (the baseline)")
    ap.add_argument("--bench", default="simulate", help="the bench target (with --against)")
    ap.add_argument("--filter", default="default_3s$", help="criterion's filter of functions")
    ap.add_argument("--rounds", type=int, default=10, help="rounds (each runs every build once)")
    ap.add_argument("--warm-up-time", type=float, default=0.3, help="criterion's, seconds")
    ap.add_argument("--measurement-time", type=float, default=1.0, help="criterion's, seconds")
    a = ap.parse_args()
    if a.rounds < 1:
        sys.exit(f"--rounds must be at least 1, got {a.rounds}")
    binaries = chosen(a.binaries, a.against, lambda cwd, target: bench(a.bench, cwd, target),
                      "bench", 2)
    labels = ["this checkout", a.against] if a.against else binaries
    args = [a.filter, "--warm-up-time", str(a.warm_up_time),
            "--measurement-time", str(a.measurement_time)]
    with tempfile.TemporaryDirectory() as tmp:
        # A first run, not counted: it warms the machine up and names the functions.
        first = run(binaries[0], args, Path(tmp) / "first")
        # Criterion spends about warm-up + measurement + analysis per function and run.
        per_run = a.warm_up_time + a.measurement_time + 1.0
        cost = a.rounds * len(binaries) * len(first) * per_run
        print(f"{len(first)} function(s) matching {a.filter!r}, {len(binaries)} builds,"
              f" {a.rounds} rounds: about {cost / 60:.1f} min", flush=True)
        times = {b: {f: [] for f in first} for b in binaries}
        homes = {b: Path(tmp) / f"build{i}" for i, b in enumerate(binaries)}
        start = time.monotonic()
        for r in range(a.rounds):
            order = binaries if r % 2 == 0 else binaries[::-1]
            for b in order:
                got = run(b, args, homes[b])
                for f in first:
                    if f not in got:
                        sys.exit(f"{b}: no result for {f} (the builds' functions differ)")
                    times[b][f].append(got[f])
            last = ", ".join(fmt(times[b][f][-1]) for f in first for b in binaries)
            print(f"round {r + 1}/{a.rounds} ({time.monotonic() - start:.0f} s): {last}", flush=True)
    base = binaries[-1]
    for f in first:
        print(f"\n{f}, {a.rounds} alternating rounds "
              f"(--warm-up-time {a.warm_up_time} --measurement-time {a.measurement_time})")
        for b, label in zip(binaries, labels):
            t = times[b][f]
            print(f"  {label}: {spread(t, fmt)}")
        for b, label in zip(binaries[:-1], labels[:-1]):
            ratios = [x / y for x, y in zip(times[b][f], times[base][f])]
            print(f"  {label} / {labels[-1]}, round by round: {spread(ratios)}; "
                  + " ".join(f"{q:.2f}" for q in ratios))


if __name__ == "__main__":
    main()
