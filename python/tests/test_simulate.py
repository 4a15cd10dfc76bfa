"""simulate(): the runs `softdrone simulate --json` reports for the shipped quick simulation
files, with their histories as numpy arrays."""
import math

import numpy as np
import pytest

import softdrone
from conftest import SOURCE_DIR, cli_json

SPECS = ["sim_lee2010_case1.json", "sim_lee2010_case2.json", "sim_grasp_trajectory.json"]


@pytest.mark.parametrize("name", SPECS)
def test_simulate_equals_cli(tmp_path, name):
    spec = SOURCE_DIR / "studies" / name
    cli = cli_json("simulate", spec, "--out", tmp_path, "--no-plots")
    runs = softdrone.simulate(spec)
    assert len(runs) == len(cli["per_run"])
    for r, expected in zip(runs, cli["per_run"]):
        assert r.status == expected["status"]
        assert r.final_position_error_m == expected["final_position_error_m"]
        decay = expected["decay_95_s"]
        assert (math.isnan(r.decay_95_s) and decay is None) or r.decay_95_s == decay
        assert r.saturated_steps == expected["saturated_steps"]
    assert max(r.final_position_error_m for r in runs) == cli["final_position_error_max_m"]


def test_histories_have_the_documented_shapes():
    r = softdrone.simulate(SOURCE_DIR / "studies" / SPECS[0])[0]
    n = len(r.time)
    assert n > 10 and np.all(np.diff(r.time) > 0)
    for array, cols in [(r.position, 3), (r.velocity, 3), (r.rotation, 9), (r.rotor_forces, 4),
                        (r.desired_position, 3)]:
        assert array.shape == (n, cols) and array.dtype == np.float64
    assert r.error_position.shape == (n,)
    np.testing.assert_allclose(r.error_position,
                               np.linalg.norm(r.position - r.desired_position, axis=1), rtol=1e-12)
    rotation = r.rotation[-1].reshape(3, 3)
    np.testing.assert_allclose(rotation @ rotation.T, np.eye(3), atol=1e-9)


def test_bad_spec_raises_value_error(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"duration_s": -1.0}')
    with pytest.raises(ValueError, match="bad.json"):
        softdrone.simulate(bad)
