"""reach(): the FEM sweep `softdrone reach --study FILE --json` reports for the same design and
options (a reach study with a "fem" object); arrays as the stubs say."""
import json
import math

import numpy as np
import pytest

import softdrone
from conftest import DESIGN2, cli_json

# One coarse step to 190 mm (tendons just taut): the test is about the binding.
OPTIONS = dict(steps=1, edge_length_m=0.016, element_order=1, flexor_rest_length_end_m=0.19)


@pytest.fixture(scope="module")
def sweep():
    return softdrone.reach(softdrone.Design.load(DESIGN2), **OPTIONS)


def test_reach_equals_cli(tmp_path, sweep):
    study = tmp_path / "reach_study.json"
    study.write_text(json.dumps({"study": "reach", "designs": [{"design": str(DESIGN2)}],
                                 "model": "fem", "fem": OPTIONS}))
    cli = cli_json("reach", "--study", study, "--out", tmp_path / "out")
    expected = cli["designs"][0]["fem"]
    mine = sweep.to_json()
    del expected["seconds"], mine["seconds"]
    assert mine == expected
    assert sweep.reach_m.tolist() == expected["reach_m"]
    assert sweep.flexor_rest_length_m.tolist() == expected["flexor_rest_length_m"]
    assert sweep.status == expected["status"] and sweep.stop_reason == expected["stop_reason"]


def test_arrays(sweep):
    s = len(sweep.reach_m)
    assert s == OPTIONS["steps"] + 1
    assert sweep.tips_m.shape == (s, 3) and sweep.joint_angles_rad.shape == (s, 3)
    assert sweep.flexor_tension_n.shape == (s,) and sweep.reach_m.dtype == np.float64
    np.testing.assert_allclose(np.linalg.norm(sweep.tips_m - sweep.base_m, axis=1), sweep.reach_m,
                               rtol=1e-12)
    assert math.isnan(sweep.fingertip_stiffness_n_per_m)  # not asked for (test_examples does)


def test_bad_options_raise_value_error():
    with pytest.raises(ValueError, match="steps"):
        softdrone.reach(softdrone.Design.load(DESIGN2), steps=0, edge_length_m=0.016)
