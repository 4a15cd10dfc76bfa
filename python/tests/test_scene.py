"""Scene.solve: the answer of `softdrone solve --json` for the same scene file, as views of the
documented shapes; body acceleration, sensitivities and bad input."""
import json

import numpy as np
import pytest

import softdrone
from conftest import DESIGN2, cli_input_error, cli_json, write_design2_scene


def assert_equals_cli(e, cli):
    assert e.status == cli["status"]
    assert e.iterations == cli["iterations"]
    assert e.factorizations == cli["factorizations"]
    assert e.residual == cli["residual"]
    assert e.load_scale_n == cli["load_scale_N"]
    assert e.fingertips.tolist() == cli["fingertips"]
    assert e.tendon_tensions.tolist() == cli["tendon_tension_N"]
    assert e.positions.shape == (cli["nodes"], 3)


@pytest.fixture(scope="module")
def scene_file(tmp_path_factory):
    return write_design2_scene(tmp_path_factory.mktemp("scene"))


@pytest.fixture(scope="module")
def solved(scene_file):
    """A scene and its first equilibrium, for the tests that only read them."""
    scene = softdrone.Scene.load(scene_file)
    return scene, scene.solve()


def test_solve_equals_cli(tmp_path, scene_file, solved):
    cli = cli_json("solve", scene_file, "--out", tmp_path / "cli.h5")
    scene, first = solved
    assert (scene.num_bodies, scene.num_nodes) == (cli["bodies"], cli["nodes"])
    assert_equals_cli(first, cli)
    # The same solver again: warm from its last factor, so another path to the same answer.
    again = scene.solve(scene.rest_lengths)
    assert again.status == "converged"
    np.testing.assert_allclose(again.fingertips, first.fingertips, rtol=0, atol=1e-9)


def test_body_acceleration_equals_the_scene_file_key(tmp_path):
    a = [0.0, 0.0, 6.0]
    accelerated = write_design2_scene(tmp_path, "accelerated.json", body_acceleration=a)
    cli = cli_json("solve", accelerated, "--out", tmp_path / "cli.h5")
    scene = softdrone.Scene.load(write_design2_scene(tmp_path))
    e = scene.solve(body_acceleration=np.array(a))  # the first solve, as the CLI's
    assert_equals_cli(e, cli)
    rest = scene.solve()
    assert np.abs(e.fingertips - rest.fingertips).max() > 1e-4


def test_shapes_dtypes_and_views(solved):
    scene, e = solved
    n, g = scene.num_nodes, scene.num_groups
    assert e.positions.shape == (n, 3) and e.positions.dtype == np.float64
    assert e.fingertips.shape == (len(e.fingertip_nodes), 3)
    assert e.fingertip_nodes.dtype == np.int32
    assert e.tendon_tensions.dtype == np.float64 and e.rest_lengths.shape == (g,)
    assert not e.positions.flags.owndata and not e.positions.flags.writeable
    np.testing.assert_array_equal(e.positions[e.fingertip_nodes], e.fingertips)
    assert scene.rest_positions().shape == (n, 3)


def test_actuator_jacobian_and_save(tmp_path, scene_file):
    scene = softdrone.Scene.load(scene_file)
    e = scene.solve()
    jacobian = e.actuator_jacobian()
    assert jacobian.shape == (3 * scene.num_nodes, scene.num_groups)
    h = 1e-4
    group = int(np.argmax(np.linalg.norm(jacobian, axis=0)))  # a group of taut tendons
    assert np.linalg.norm(jacobian[:, group]) > 0.1
    lengths = scene.rest_lengths.copy()
    lengths[group] -= h
    moved = scene.solve(lengths)
    difference = (e.positions - moved.positions).reshape(-1) / h
    column = jacobian[:, group]
    assert np.linalg.norm(difference - column) < 1e-2 * np.linalg.norm(column)
    with pytest.raises(RuntimeError, match="solved again"):
        e.actuator_jacobian()  # the scene has moved on
    with pytest.raises(RuntimeError, match="solved again"):
        e.save(tmp_path / "stale.h5")
    assert not (tmp_path / "stale.h5").exists()
    moved.save(tmp_path / "r.h5")  # the HDF5 of `softdrone solve --out`
    assert (tmp_path / "r.h5").stat().st_size > 0


def test_bad_input_raises_value_error(tmp_path, scene_file, solved):
    bad = tmp_path / "bad.json"
    content = json.loads(scene_file.read_text())
    content["pin_stiffness"] = -1.0
    bad.write_text(json.dumps(content))
    expected = cli_input_error("solve", bad, "--out", tmp_path / "r.h5")
    with pytest.raises(ValueError) as error:
        softdrone.Scene.load(bad)
    assert str(error.value) == expected and "pin_stiffness" in str(error.value)
    with pytest.raises(ValueError, match="rest_lengths"):
        solved[0].solve([0.19, 0.19])


def test_a_scene_from_a_dict_equals_its_file(tmp_path, scene_file, solved):
    content = json.loads(scene_file.read_text())
    content["mesh"]["design"] = "design2.json"  # relative to base_dir
    scene = softdrone.Scene.from_dict(content, base_dir=DESIGN2.parent)
    e = scene.solve()
    assert e.fingertips.tolist() == solved[1].fingertips.tolist()
    assert e.iterations == solved[1].iterations
    content["pin_stiffness"] = -1.0
    with pytest.raises(ValueError, match="pin_stiffness"):
        softdrone.Scene.from_dict(content, base_dir=DESIGN2.parent)
