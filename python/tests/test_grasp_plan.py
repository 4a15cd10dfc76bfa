"""plan_grasp(): the plan `softdrone plan-grasp --json` makes of the shipped kinematic plan file,
its byte stream, and its schedule on numpy arrays."""
import numpy as np
import pytest

import softdrone
from conftest import SOURCE_DIR, cli_json

PLAN = SOURCE_DIR / "studies" / "grasp_plan_kinematic.json"


def ik_fields(r):
    return {"status": r.status, "initial_rest_lengths_m": r.initial_rest_lengths_m.tolist(),
            "rest_lengths_m": r.rest_lengths_m.tolist(), "objective": r.objective,
            "initial_objective": r.initial_objective, "fingertips": r.fingertips.tolist(),
            "iterations": r.iterations, "solves": r.solves, "failed_trials": r.failed_trials,
            "kkt_error": r.kkt_error}


def test_plan_equals_cli(tmp_path):
    cli = cli_json("plan-grasp", PLAN, "--out", tmp_path)
    p = softdrone.plan_grasp(PLAN)
    assert (p.status, p.model) == (cli["status"], cli["model"])
    assert (p.t_a_s, p.t_g_s, p.t_f_s) == (cli["t_a_s"], cli["t_g_s"], cli["t_f_s"])
    assert p.leading_fingers == cli["leading_fingers"]
    assert p.initial_rest_lengths_m.tolist() == cli["initial_rest_lengths_m"]
    assert p.j_tendon_m_s == cli["j_tendon_m_s"]
    for mine, theirs in [(p.approach, cli["approach"]), (p.grasp, cli["grasp"])]:
        del theirs["time_s"]
        assert ik_fields(mine) == theirs
    assert p.setpoints() == (tmp_path / "setpoints.bin").read_bytes()


def test_schedule_on_arrays():
    p = softdrone.plan_grasp(PLAN)
    t = np.linspace(0.0, p.t_f_s, 7).reshape(7, 1)
    lengths = p.rest_lengths(t)
    assert lengths.shape == (7, 1, 4) and lengths.dtype == np.float64
    np.testing.assert_array_equal(lengths[0, 0], p.initial_rest_lengths_m)
    np.testing.assert_allclose(p.rest_lengths(np.array([p.t_g_s]))[0], p.grasp.rest_lengths_m,
                               rtol=0, atol=1e-12)


def test_bad_plan_raises_value_error(tmp_path):
    bad = tmp_path / "bad.json"
    text = PLAN.read_text().replace('"../', f'"{PLAN.parent}/../')
    bad.write_text(text.replace('"grasp_time', '"no_such_key": 1, "grasp_time'))
    with pytest.raises(ValueError, match="no_such_key"):
        softdrone.plan_grasp(bad)
