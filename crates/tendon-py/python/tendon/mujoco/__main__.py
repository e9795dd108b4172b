"""``python -m tendon.mujoco workspace MODEL.xml --samples N --out DIR``: the workspace analysis
of a MuJoCo model (:func:`tendon.workspace`) from the shell. Writes ``DIR/summary.json``,
``DIR/poses.jsonl`` (one line per pose, the format ``tendon workspace FILE.jsonl`` reads) and
one heat map per ``--plot`` pair and ``--metric`` (``DIR/heatmap_<metric>_<x>_<y>.svg``, as ``tendon workspace`` names them). Bad input: one
line on stderr, exit status 2; nothing is written unless the whole analysis succeeded."""

import argparse
import json
import os
import sys
from typing import List, Optional


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m tendon.mujoco",
        description="Tendon-routing analyses of MuJoCo models.",
    )
    sub = p.add_subparsers(dest="command", required=True)
    w = sub.add_parser(
        "workspace",
        help="where in its range of motion a model's routing works",
        description="Sample a model's limited hinge and slide joints and analyse A(q) at each "
        "pose: feasibility, margin, UD1, torque capacities within the actuators' force bounds.",
    )
    w.add_argument("model", help="MJCF file (MODEL.xml)")
    w.add_argument("--samples", type=int, help="number of scrambled-Halton poses")
    w.add_argument(
        "--grid",
        help="a grid instead of samples: JOINT=K,JOINT=K,... (K positions over each range)",
    )
    w.add_argument("--joints", help="joints to sample, comma-separated (default: every limited one)")
    w.add_argument("--seed", type=int, default=0, help="seed of the scrambling (default 0)")
    w.add_argument(
        "--forces",
        choices=("model", "none"),
        default="model",
        help="tendon force bounds from the model's actuators (default) or none (no capacities)",
    )
    w.add_argument(
        "--plot",
        action="append",
        metavar="X,Y",
        help="a heat map over joints X and Y (repeatable; default: the first two sampled joints)",
    )
    w.add_argument(
        "--metric",
        action="append",
        help="heat map metric: feasible, margin, ud1, capacity:+JOINT, capacity:-JOINT "
        "(repeatable; default: feasible, margin and ud1)",
    )
    w.add_argument("--threads", type=int, help="analysis threads (default: all cores)")
    w.add_argument("--out", required=True, help="output directory (created if absent)")
    return p


def _file_name(metric: str, x: str, y: str, joint_names: List[str]) -> str:
    """``heatmap_<metric>_<x>_<y>.svg`` as ``tendon workspace`` names its maps
    (``capacity:+J`` becomes ``capacity+NAME``)."""
    from .. import _tendon

    label = _tendon._workspace_metric(metric, joint_names)[3]
    return _tendon._workspace_heatmap_file_name(label, x, y)


def main(argv: Optional[List[str]] = None) -> int:
    """Run the command line ``argv`` (default ``sys.argv[1:]``); returns the exit status."""
    args = _parser().parse_args(argv)
    from .. import _tendon
    from ..workspace import workspace

    def _check_writable(path: str, what: str, directory: bool = False) -> None:
        try:
            _tendon._check_writable(path, directory)
        except ValueError as e:
            raise ValueError(f"{what}: {e}") from None

    _write_atomic = _tendon._write_text_atomic
    from . import load_model

    try:
        grid = None
        if args.grid is not None:
            grid = {}
            for part in args.grid.split(","):
                name, sep, k = part.partition("=")
                if not sep or not k.strip().isdigit():
                    raise ValueError(f"--grid entry {part!r} is not JOINT=K")
                grid[name.strip()] = int(k)
        joints = [j.strip() for j in args.joints.split(",")] if args.joints else None
        if args.samples is None and grid is None:
            raise ValueError("give --samples N or --grid JOINT=K,...")
        _check_writable(args.out, "--out", directory=True)  # made once the analysis succeeded
        if os.path.isdir(args.out):
            for name in ("summary.json", "poses.jsonl"):
                _check_writable(os.path.join(args.out, name), "--out")
        pairs = []
        for spec in args.plot or []:
            xy = [s.strip() for s in spec.split(",")]
            if len(xy) != 2:
                raise ValueError(f"--plot {spec!r} is not X,Y")
            pairs.append((xy[0], xy[1]))
        metrics = args.metric or ["feasible", "margin", "ud1"]
        model = load_model(args.model)
        options = dict(
            joints=joints,
            seed=args.seed,
            forces=None if args.forces == "none" else "model",
            threads=args.threads,
        )
        # every option checked on one pose before the long work
        probe = workspace(
            model,
            grid={k: 1 for k in grid} if grid else None,
            samples=None if grid else 1,
            **options,
        )
        for x, y in pairs:
            for m in metrics:
                probe.plot(x, y, metric=m)
        report = workspace(model, samples=args.samples, grid=grid, **options)
        sampled = report.summary["sampled_joints"]
        if not pairs and len(sampled) >= 2:
            pairs = [(sampled[0], sampled[1])]
        svgs = {
            _file_name(m, x, y, report.joint_names): report.plot(x, y, metric=m)
            for x, y in pairs
            for m in metrics
        }
        summary = json.dumps(report.summary, indent=1) + "\n"
        os.makedirs(args.out, exist_ok=True)
        report.write_jsonl(os.path.join(args.out, "poses.jsonl"))
        for name, svg in svgs.items():
            _write_atomic(os.path.join(args.out, name), svg)
        _write_atomic(os.path.join(args.out, "summary.json"), summary)
    except ValueError as e:
        print(f"error: {str(e).splitlines()[0]}", file=sys.stderr)
        return 2
    s = report.summary
    print(
        f"{s['poses']} poses of {len(s['joints'])} joints, {len(s['tendons'])} tendons: "
        f"feasible_fraction {s.get('feasible_fraction')}, ud1_mean {s.get('ud1_mean')}; "
        f"wrote {args.out}/summary.json, poses.jsonl"
        + (f" and {len(svgs)} heat maps" if svgs else "")
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
