"""ik(): the rest lengths `softdrone ik --json` finds for the same scene, objective and target."""
import numpy as np
import pytest

import softdrone
from conftest import cli_json

TARGET = [0.2, 0.0, -0.15]


def test_ik_equals_cli(design2_scene):
    cli = cli_json("ik", design2_scene, "--objective", "grasp", "--target",
                   ",".join(map(str, TARGET)))
    r = softdrone.ik(softdrone.Scene.load(design2_scene), np.array(TARGET), objective="grasp")
    assert r.status == cli["status"]
    assert r.rest_lengths_m.tolist() == cli["rest_lengths_m"]
    assert r.initial_rest_lengths_m.tolist() == cli["initial_rest_lengths_m"]
    assert r.objective == cli["objective"] and r.initial_objective == cli["initial_objective"]
    assert r.fingertips.tolist() == cli["fingertips"]
    assert (r.iterations, r.solves, r.failed_trials) == (
        cli["iterations"], cli["solves"], cli["failed_trials"])
    assert r.newton_iterations == cli["newton_iterations"]
    assert r.rest_lengths_m.shape == (4,) and r.fingertips.dtype == np.float64


def test_bad_input_raises_value_error(design2_scene):
    scene = softdrone.Scene.load(design2_scene)
    with pytest.raises(ValueError, match="objective"):
        softdrone.ik(scene, TARGET, objective="hug")
    with pytest.raises(ValueError, match="initial"):
        softdrone.ik(scene, TARGET, initial=[0.1, 0.19, 0.19, 0.19])
