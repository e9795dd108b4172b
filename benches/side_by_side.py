"""What the side-by-side scripts (`bench_rounds.py`, `process_wall.py`) share: the builds they
compare (given binaries, or this checkout and another git revision, built in a worktree of the
revision under target/bench-rounds/ that is made once and reused, cargo reporting the executable)
and the spread of a figure they print. Standard library only.
"""

import json
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def worktree(rev):
    """A worktree of `rev` under target/bench-rounds/ (made once, reused)."""
    p = subprocess.run(["git", "rev-parse", "--verify", f"{rev}^{{commit}}"], cwd=ROOT,
                       capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"--against {rev}: not a commit of this repository ({p.stderr.strip()})")
    commit = p.stdout.strip()
    tree = ROOT / "target" / "bench-rounds" / commit[:12]
    if not (tree / "Cargo.toml").exists():
        tree.parent.mkdir(parents=True, exist_ok=True)
        r = subprocess.run(["git", "worktree", "add", "--detach", str(tree), commit], cwd=ROOT,
                           capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit(f"git worktree add {tree} {commit}: {r.stderr.strip()}")
    return tree


def executable(cmd, cwd, target_dir, name, kind):
    """Runs the cargo build `cmd` (with `--message-format=json`, and `--target-dir` when
    `target_dir` is given) in `cwd`: the path of the executable of target `name` of kind `kind`
    ("bench" or "bin")."""
    if target_dir is not None:
        cmd = [*cmd, "--target-dir", str(target_dir)]
    print(f"building `{name}` in {cwd} ...", flush=True)
    p = subprocess.run([*cmd, "--message-format=json"], cwd=cwd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"{' '.join(cmd)} in {cwd}: exit {p.returncode}:\n{p.stderr.strip()[-2000:]}")
    for line in p.stdout.splitlines():
        try:
            msg = json.loads(line)
        except json.JSONDecodeError:
            continue
        target = msg.get("target", {})
        if msg.get("executable") and target.get("name") == name and kind in target.get("kind", []):
            return msg["executable"]
    sys.exit(f"{' '.join(cmd)} in {cwd}: no executable `{name}` in its output")


def bench(name, cwd=ROOT, target_dir=None):
    """The criterion bench binary `name`, built in the workspace at `cwd`."""
    return executable(["cargo", "bench", "--bench", name, "--no-run"], cwd, target_dir, name,
                      "bench")


def cli(cwd=ROOT, target_dir=None):
    """The release `tendon` binary, built in the workspace at `cwd`."""
    return executable(["cargo", "build", "--release", "-p", "tendon-cli"], cwd, target_dir,
                      "tendon", "bin")


def this_and(rev, build):
    """`build()` of this checkout and of `rev` (in its worktree, with a target directory of its
    own): the two paths."""
    tree = worktree(rev)
    return [build(ROOT, None), build(tree, tree / "target")]


def chosen(binaries, against, build, what, least=1):
    """The builds a script compares: `binaries` as given (at least `least` of them, each a file),
    or with `against` = REV this checkout's and REV's, built by `build(cwd, target_dir)`; exits
    with one line naming the problem otherwise. `what` names the binaries in that line."""
    if against:
        if binaries:
            sys.exit(f"give either --against REV or {what} binaries, not both")
        return this_and(against, build)
    if len(binaries) < least:
        count = {1: "one", 2: "two"}.get(least, str(least))
        sys.exit(f"give {count} or more {what} binaries, or --against REV")
    missing = [b for b in binaries if not Path(b).is_file()]
    if missing:
        sys.exit(f"no such {what} binary: {missing[0]}")
    return list(binaries)


def spread(values, show=lambda v: f"{v:.3f}"):
    """`median M (min-max)` of `values`, each shown by `show`."""
    return f"median {show(statistics.median(values))} ({show(min(values))}-{show(max(values))})"
