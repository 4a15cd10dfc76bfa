"""min_snap(): the trajectory `softdrone trajectory --json --csv` solves for the shipped files,
evaluated on numpy arrays (the CSV's 12 significant digits compared as printed)."""
import csv

import numpy as np
import pytest

import softdrone
from conftest import SOURCE_DIR, cli_json

SPECS = ["trajectory_10_segments.json", "trajectory_grasp.json"]


@pytest.mark.parametrize("name", SPECS)
def test_min_snap_equals_cli(tmp_path, name):
    spec = SOURCE_DIR / "studies" / name
    cli = cli_json("trajectory", spec, "--out", tmp_path / "t.h5", "--csv", tmp_path / "t.csv")
    r = softdrone.min_snap(spec)
    p = r.trajectory
    assert r.snap_cost == cli["snap_cost"]
    assert r.constraint_residual == cli["constraint_residual"]
    assert (p.segments, p.degree, p.times) == (cli["segments"], cli["degree"], cli["times"])
    rows = list(csv.reader(open(tmp_path / "t.csv")))[1:]
    t = p.start_time + np.arange(cli["samples"]) / 100.0  # the CLI's times at its 100 Hz
    assert [f"{v:.12g}" for v in t] == [row[0] for row in rows]
    position, velocity, acceleration = p(t), p(t, order=1), p(t, order=2)
    mine = np.column_stack([position[:, :3], velocity[:, :3], acceleration[:, :3],
                            position[:, 3], velocity[:, 3]])
    printed = [[f"{v:.12g}" for v in row] for row in mine]
    assert printed == [row[1:] for row in rows]


def test_evaluates_arrays_of_any_shape():
    p = softdrone.min_snap(SOURCE_DIR / "studies" / SPECS[0]).trajectory
    t = np.linspace(p.start_time, p.end_time, 12).reshape(3, 4)
    values = p(t)
    assert values.shape == (3, 4, 4) and values.dtype == np.float64
    np.testing.assert_array_equal(values[1, 2], p(np.array([t[1, 2]]))[0])
    assert p(np.array([p.end_time + 1.0]), order=1)[0].tolist() == [0.0, 0.0, 0.0, 0.0]
    assert len(p.coefficients) == p.segments
    assert p.coefficients[0].shape == (p.degree + 1, 4)


def test_bad_spec_raises_value_error(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"waypoints": [{"t": 1.0, "p": [0, 0, 0]}, {"t": 0.5, "p": [1, 0, 0]}]}')
    with pytest.raises(ValueError, match="bad.json"):
        softdrone.min_snap(bad)
