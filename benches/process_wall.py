#!/usr/bin/env python3
"""Whole-process figures of `tendon simulate`, several builds side by side.

Runs `BINARY simulate --duration D --json --quiet [--out FILE]` as fresh processes, the builds
alternating run by run (so that a drift in the machine's speed hits them alike), and prints per
build: the process wall time (as the caller waits for it: start, setup, loop, log, exit), the
real-time factor of the best run and the best of 3 for each group of 3 runs (the issue's
acceptance measure), the loop's wall (`loop_wall_s` of the summary), the process wall over the
loop's wall, the summary's `real_time_factor` over D / process wall (1 when the summary tells
the truth about the whole process) and the minor page faults of each process (a cost that no
instruction count shows: benches/README.md, "The allocator"). With several builds, the ratios to
the last one: of the medians, and run by run (neighbours in time, so that a drift of the
machine's speed cancels more).

    python3 benches/process_wall.py target/release/tendon OTHER/tendon --runs 15
    python3 benches/process_wall.py --against 28de43c --runs 15   # builds both (side_by_side.py)

Every run writes over the same output file, as a user's rerun does. Standard library only.
"""

import argparse
import json
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from side_by_side import chosen, cli, spread


def run(binary, duration, out, extra=()):
    """One fresh process: (process wall s, its JSON summary, its minor page faults)."""
    cmd = [binary, "simulate", "--duration", str(duration), "--json", "--quiet", *extra]
    if out is not None:
        cmd += ["--out", str(out)]
    faults = resource.getrusage(resource.RUSAGE_CHILDREN).ru_minflt
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    faults = resource.getrusage(resource.RUSAGE_CHILDREN).ru_minflt - faults
    if p.returncode != 0:
        sys.exit(f"{' '.join(cmd)}: exit {p.returncode}: {p.stderr.strip()}")
    return wall, json.loads(p.stdout), faults


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("binaries", nargs="*", help="tendon binaries to compare (the last is the baseline)")
    ap.add_argument("--against", metavar="REV", help="build this checkout's and REV's `tendon` (the baseline)")
    ap.add_argument("--runs", type=int, default=15, help="fresh processes per build")
    ap.add_argument("--duration", type=float, default=3.0, help="simulated seconds")
    ap.add_argument("--no-out", action="store_true", help="run without --out (nothing logged)")
    ap.add_argument("--dir", type=Path, help="where the output files go (default: a temporary directory)")
    ap.add_argument("--extra", default="", help="more arguments for simulate, e.g. '--compression none'")
    a = ap.parse_args()
    if a.runs < 1:
        sys.exit(f"--runs must be at least 1, got {a.runs}")
    a.binaries = chosen(a.binaries, a.against, cli, "tendon")
    tmp = None if a.dir else tempfile.TemporaryDirectory()
    where = a.dir or Path(tmp.name)
    outs = {b: None if a.no_out else where / f"run{i}.mcap" for i, b in enumerate(a.binaries)}
    runs = {b: [] for b in a.binaries}
    extra = a.extra.split()
    for b in a.binaries:  # one warm-up run each (page cache, the output file exists)
        run(b, a.duration, outs[b], extra)
    for _ in range(a.runs):
        for b in a.binaries:
            runs[b].append(run(b, a.duration, outs[b], extra))
    print(f"{a.runs} alternating runs of `simulate --duration {a.duration}"
          f"{'' if a.no_out else ' --out FILE'}{' ' + a.extra if a.extra else ''}` per build")
    for b in a.binaries:
        walls = [w for w, _, _ in runs[b]]
        # Builds before issue 15 have no `loop_wall_s` (and timed only the loop).
        loops = [s.get("loop_wall_s") for _, s, _ in runs[b]]
        over_loop = [w / l if l else None for w, l in zip(walls, loops)]
        honest = [s["real_time_factor"] / (a.duration / w) if "real_time_factor" in s else None
                  for w, s, _ in runs[b]]
        # The acceptance's measure: the best of 3 fresh processes, for each group of 3 runs.
        groups = [a.duration / min(walls[i:i + 3]) for i in range(0, len(walls) - 2, 3)]
        best3 = (f"{min(groups):.1f} / {statistics.median(groups):.1f} / {max(groups):.1f}"
                 if groups else "fewer than 3 runs")
        print(f"{b}\n  process wall: median {1e3 * statistics.median(walls):.1f} ms, "
              f"min {1e3 * min(walls):.1f} ms (real-time factor {a.duration / min(walls):.1f})\n"
              f"  real-time factor, best of 3 in {len(groups)} groups of 3 runs: "
              f"min / median / max {best3}\n"
              f"  loop wall: {figure(loops, lambda v: f'{1e3 * v:.1f} ms')}\n"
              f"  process / loop wall: {figure(over_loop)}\n"
              f"  summary real_time_factor / (duration / process wall): {figure(honest)}\n"
              f"  minor page faults: {spread([f for _, _, f in runs[b]], lambda v: f'{v:.0f}')}")
    if len(a.binaries) > 1:
        last = a.binaries[-1]
        base = statistics.median([w for w, _, _ in runs[last]])
        for b in a.binaries[:-1]:
            m = statistics.median([w for w, _, _ in runs[b]])
            print(f"median process wall {b} / {last}: {m / base:.2f}")
            # Run by run (neighbours in time, so a drift in the machine's speed cancels more).
            pairs = list(zip(runs[b], runs[last]))
            walls = [x[0] / y[0] for x, y in pairs]
            loops = [ratio(x[1].get("loop_wall_s"), y[1].get("loop_wall_s")) for x, y in pairs]
            print(f"  process wall {b} / {last}, run by run: {figure(walls)}")
            print(f"  loop wall {b} / {last}, run by run: {figure(loops)}")


def ratio(x, y):
    """x / y, or None when either is missing."""
    return x / y if x is not None and y else None


def figure(values, show=lambda v: f"{v:.3f}"):
    """The spread of `values`, or why there is none (a build without the figure)."""
    if any(v is None for v in values):
        return "not in the summary (a build before issue 15)"
    return spread(values, show)


if __name__ == "__main__":
    main()
