"""The side-by-side scripts of benches/ on stand-in binaries: bench_rounds.py reads criterion's
lines (names on the same line or the line before, every unit), alternates the rounds and reports
the builds' ratios; process_wall.py reads the summaries, also of a build before issue 15."""

import stat
import subprocess
import sys
from pathlib import Path

import pytest

BENCHES = Path(__file__).resolve().parents[2] / "benches"
SCRIPT = BENCHES / "bench_rounds.py"


def fake_bench(tmp_path, name, lines):
    """An executable that prints `lines` as a criterion bench binary would and logs its calls."""
    path = tmp_path / name
    log = tmp_path / "calls.log"
    body = "\n".join(f"echo '{line}'" for line in lines)
    path.write_text(f"#!/bin/sh\necho {name} >> {log}\n{body}\n")
    path.chmod(path.stat().st_mode | stat.S_IXUSR)
    return path


def run(*args):
    return subprocess.run([sys.executable, str(SCRIPT), *map(str, args)],
                          capture_output=True, text=True)


def test_ratios_round_by_round(tmp_path):
    new = fake_bench(tmp_path, "new", [
        "Benchmarking simulate/default_3s: Analyzing",
        "simulate/default_3s     time:   [99.0 ms 100.0 ms 101.0 ms]",
        "simulate/a_function_with_a_long_name",
        "                        time:   [1.9 µs 2.0 µs 2.1 µs]",
    ])
    old = fake_bench(tmp_path, "old", [
        "simulate/default_3s     time:   [0.19 s 0.2 s 0.21 s]",
        "                        change: [+1.0% +2.0% +3.0%] (p = 0.01 < 0.05)",
        "simulate/a_function_with_a_long_name",
        "                        time:   [990 ns 1000 ns 1010 ns]",
    ])
    p = run(new, old, "--rounds", 3)
    assert p.returncode == 0, p.stderr
    out = p.stdout
    assert "2 function(s)" in out and "3 rounds" in out
    # 100 ms against 0.2 s, 2 µs against 1000 ns, every round.
    assert "median 0.500 (0.500-0.500)" in out
    assert "median 2.000 (2.000-2.000)" in out
    assert "median 100 ms" in out and "median 200 ms" in out
    # One run for the function list, then three rounds, the order flipping each round.
    calls = (tmp_path / "calls.log").read_text().split()
    assert calls == ["new", "new", "old", "old", "new", "new", "old"]


def test_names_with_spaces_stay_apart(tmp_path):
    """Functions named with spaces (the canonical bench's `workspace n=3 m=4`), on the time's
    line or the line before, are read as whole names: no two of them merge."""
    lines = [
        "Warning: Unable to complete 100 samples in 1.0s.",
        "canonical/workspace n=3 m=4",
        "                        time:   [1.0 µs 1.0 µs 1.0 µs]",
        "canonical/workspace n=4 m=8",
        "                        time:   [3.0 µs 3.0 µs 3.0 µs]",
        "c/w n=3 m=6             time:   [2.0 µs 2.0 µs 2.0 µs]",
    ]
    new = fake_bench(tmp_path, "new", lines)
    old = fake_bench(tmp_path, "old", [line.replace(" µs", " ns") for line in lines])
    p = run(new, old, "--rounds", 1)
    assert p.returncode == 0, p.stderr
    out = p.stdout
    assert "3 function(s)" in out
    for name, median in [("canonical/workspace n=3 m=4", "1 µs"),
                         ("canonical/workspace n=4 m=8", "3 µs"),
                         ("c/w n=3 m=6", "2 µs")]:
        assert f"{name}, 1 alternating rounds" in out
        block = out.split(f"{name}, 1 alternating rounds")[1]
        assert f"median {median}" in block.splitlines()[1]


@pytest.mark.parametrize("with_binaries, args, message", [
    (True, ["--rounds", "0"], "--rounds must be at least 1"),
    (False, [], "give two or more bench binaries"),
])
def test_bad_arguments_are_one_line(tmp_path, with_binaries, args, message):
    builds = [fake_bench(tmp_path, b, ["x/y time:   [1 ms 1 ms 1 ms]"]) for b in ("new", "old")]
    p = run(*(builds if with_binaries else []), *args)
    assert p.returncode != 0
    assert message in p.stderr
    assert len(p.stderr.strip().splitlines()) == 1


def test_a_missing_binary_and_a_missing_function_are_named(tmp_path):
    new = fake_bench(tmp_path, "new", ["x/y     time:   [1 ms 1 ms 1 ms]"])
    p = run(new, tmp_path / "absent")
    assert p.returncode != 0 and "no such bench binary" in p.stderr and "absent" in p.stderr
    other = fake_bench(tmp_path, "other", ["x/z     time:   [1 ms 1 ms 1 ms]"])
    p = run(new, other, "--rounds", 1)
    assert p.returncode != 0 and "no result for x/y" in p.stderr


def fake_tendon(tmp_path, name, summary):
    """An executable that answers `simulate ... --json` with the JSON object `summary`."""
    path = tmp_path / name
    path.write_text(f"#!/bin/sh\necho '{summary}'\n")
    path.chmod(path.stat().st_mode | stat.S_IXUSR)
    return path


def test_process_wall_reads_old_and_new_summaries(tmp_path):
    new = fake_tendon(tmp_path, "new", '{"loop_wall_s": 0.001, "real_time_factor": 2000.0}')
    old = fake_tendon(tmp_path, "old", '{"real_time_factor": 3000.0}')
    p = subprocess.run([sys.executable, str(BENCHES / "process_wall.py"), str(new), str(old),
                        "--runs", "3", "--no-out"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    out = p.stdout
    assert "3 alternating runs" in out
    assert out.count("best of 3 in 1 groups of 3 runs") == 2
    # The old build has no loop wall: said, not guessed.
    lines = [line.strip() for line in out.splitlines()]
    assert lines.count("loop wall: not in the summary (a build before issue 15)") == 1
    assert sum(line.startswith("loop wall: median") for line in lines) == 1
    assert sum(line.startswith("process / loop wall: median") for line in lines) == 1
    assert "loop wall " + str(new) + " / " + str(old) + ", run by run: not in the summary" in out
    assert "process wall " + str(new) + " / " + str(old) + ", run by run: median" in out


def test_process_wall_counts_each_process_page_faults(tmp_path):
    """The faults are the child's own: a stand-in that touches 64 MB more shows about 16 k
    more minor page faults than one that does not."""
    summary = '{"loop_wall_s": 0.001, "real_time_factor": 2000.0}'
    lean = fake_tendon(tmp_path, "lean", summary)
    heavy = tmp_path / "heavy"
    heavy.write_text(f"#!{sys.executable}\nb = bytearray(64 << 20)\nprint('{summary}')\n")
    heavy.chmod(heavy.stat().st_mode | stat.S_IXUSR)
    p = subprocess.run([sys.executable, str(BENCHES / "process_wall.py"), str(heavy), str(lean),
                        "--runs", "2", "--no-out"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    faults = [int(line.split("median ")[1].split()[0]) for line in p.stdout.splitlines()
              if "minor page faults" in line]
    assert len(faults) == 2
    assert faults[0] - faults[1] > 12_000, faults


@pytest.mark.parametrize("args, message", [
    ([], "give one or more tendon binaries"),
    (["/no/such/tendon"], "no such tendon binary: /no/such/tendon"),
    (["--runs", "0", "/bin/true"], "--runs must be at least 1"),
])
def test_process_wall_bad_arguments_are_one_line(args, message):
    p = subprocess.run([sys.executable, str(BENCHES / "process_wall.py"), *args],
                       capture_output=True, text=True)
    assert p.returncode != 0
    assert message in p.stderr
    assert len(p.stderr.strip().splitlines()) == 1
