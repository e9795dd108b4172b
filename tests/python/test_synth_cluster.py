"""The synthesis split into picklable work units (issue 27): ``tendon.SynthJob(config).units(k)``,
``unit.run()`` anywhere, ``job.merge(results)``; and ``tendon.synthesize(config, client=...)`` on a
dask.distributed LocalCluster of two worker processes. Each gives the files of the local run
byte for byte (report.json, report.md and the SVG schematics; the measured times are in
timing.json)."""

import json
import pathlib
import pickle
import sys

import pytest

import tendon

# A two-joint finger, 3 or 4 tendons: 16 candidate structures, enumerated by every unit (the
# configuration of the Rust tests of the synthesis job too).
SMALL = (
    pathlib.Path(__file__).resolve().parents[2] / "crates/tendon-synth/tests/data/finger_2dof.toml"
).read_text()


def report_files(d):
    """The bytes of every file of the report in directory `d` but the measured timing.json."""
    assert json.loads((d / "timing.json").read_text())["elapsed_seconds"] > 0
    return {p.name: p.read_bytes() for p in sorted(d.iterdir()) if p.name != "timing.json"}


@pytest.fixture(scope="module")
def local(tmp_path_factory):
    d = tmp_path_factory.mktemp("local")
    rep = tendon.synthesize_report(SMALL, out=d)
    assert rep["candidates"] == 16 and len(rep["designs"]) > 3
    return report_files(d)


def test_units_pickled_run_and_merged_give_the_local_report(tmp_path, local):
    job = tendon.SynthJob(SMALL)
    job = pickle.loads(pickle.dumps(job))
    for k in (1, 4, 50):
        units = job.units(k)
        assert [(u.index, u.count) for u in units] == [(i, k) for i in range(k)]
        shipped = [pickle.loads(pickle.dumps(u)) for u in units]
        results = [pickle.loads(pickle.dumps(u.run())) for u in reversed(shipped)]
        assert sum(r["candidates"] for r in results) == 16
        d = tmp_path / f"k{k}"
        merged = job.merge(results, out=d)
        assert merged["candidates"] == 16
        assert report_files(d) == local, f"k = {k}"


def test_merge_refuses_missing_and_foreign_results():
    job = tendon.SynthJob(SMALL)
    results = [u.run() for u in job.units(3)]
    with pytest.raises(ValueError, match="part 1/3 missing"):
        job.merge([results[0], results[2]])
    other = tendon.SynthJob(SMALL.replace("top = 2", "top = 3"))
    with pytest.raises(ValueError, match="another configuration"):
        other.merge(results)
    with pytest.raises(ValueError, match="not a result of SynthUnit.run"):
        job.merge([{"candidates": 3}])


def test_unit_progress_reports_its_stages():
    seen = []
    tendon.SynthJob(SMALL).units(2)[0].run(progress=lambda stage, done, total: seen.append((stage, done, total)))
    stages = {s for s, _, _ in seen}
    assert {"enumerating", "geometry"} <= stages, stages
    last = {s: (d, t) for s, d, t in seen}
    assert all(d == t for d, t in last.values()), last


def test_synthesize_on_a_local_cluster_of_processes_gives_the_local_report(tmp_path, local):
    distributed = pytest.importorskip("distributed")
    seen = []
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True) as cluster:
        with distributed.Client(cluster) as client:
            rep = tendon.synthesize_report(
                SMALL,
                out=tmp_path,
                client=client,
                units=6,
                progress=lambda stage, done, total: seen.append((stage, done, total)),
            )
            designs = tendon.synthesize(SMALL, client=client, top=2)
    assert report_files(tmp_path) == local
    assert rep["candidates"] == 16
    # Progress as the results complete: one step per unit, after the start of the stage.
    assert seen == [("units", k, 6) for k in range(7)]
    assert [d["rank"] for d in designs] == [1, 2]


def test_the_dask_example_gives_the_local_report(tmp_path, py_examples, local):
    pytest.importorskip("distributed")
    sys.path.insert(0, str(py_examples))
    try:
        import dask_synth
    finally:
        sys.path.pop(0)
    (tmp_path / "design.toml").write_text(SMALL)
    out = tmp_path / "report"
    report = dask_synth.main(str(tmp_path / "design.toml"), str(out))
    assert report["candidates"] == 16
    assert report_files(out) == local
