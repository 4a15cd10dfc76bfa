"""The reduced model from Python: train_rom() as `softdrone rom train`, Scene.solve(rom=...) as
`solve --rom` and ik(rom=...) as `ik --rom` (to the last printed digit), the reduced actuator
Jacobian against differences of reduced solves, and the errors a wrong model raises."""
import json
import warnings

import numpy as np
import pytest

import softdrone
from conftest import cli_input_error, cli_json, run_cli, write_design2_scene

LENGTHS = (0.205, 0.214, 0.192, 0.200)
TRAINING = dict(samples=8, validation=1, rest_length_range=(0.185, 0.22))


def coarse_gripper(directory, name="scene.json", **extra):
    """Two facing fingers of Design 2, linear tets, 16 mm: a training of seconds."""
    return write_design2_scene(directory, name, fingers=(0, 2), edge_length_m=0.016,
                               mesh_keys={"facet_distance_m": 0.002}, rest_lengths=LENGTHS,
                               **extra)


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    """The scene file, its Scene, the ROM trained by Python and the progress lines."""
    directory = tmp_path_factory.mktemp("rom")
    path = coarse_gripper(directory)
    scene = softdrone.Scene.load(path)
    lines = []
    rom = softdrone.train_rom(scene, directory / "finger.rom.h5", progress=lines.append,
                              **TRAINING)
    return path, scene, rom, lines


def test_training_equals_cli(tmp_path, trained):
    path, _, rom, lines = trained
    assert rom.path.exists()
    assert any("training sample 8/8" in line for line in lines)
    cli = cli_json("rom", "train", path, "--out", tmp_path / "cli.rom.h5", "--samples", 8,
                   "--validation", 1, "--rest-length-range", "0.185,0.22")
    summary = rom.summary
    # Two workers solve the samples in the order they finish: the same model to the solver's
    # tolerance, not bit for bit (docs/rom.md "Training").
    for key in set(cli) - {"out", "training_s"}:
        if isinstance(cli[key], float):
            assert summary[key] == pytest.approx(cli[key], rel=1e-6, abs=1e-12), key
        else:
            assert summary[key] == cli[key], key
    assert 2 <= rom.modes == summary["modes"]
    assert rom.basis.shape == (3 * summary["nodes"], rom.modes)
    box = rom.training_box
    np.testing.assert_array_equal(box["rest_length_min_m"], [0.185, 0.185])
    assert box["max_acceleration_m_s2"] == 5.0
    again = softdrone.ReducedModel.load(rom.path)
    assert again.summary == summary and again.fingerprint == rom.fingerprint


def test_solve_on_the_rom_equals_cli(tmp_path, trained):
    path, _, rom, _ = trained
    cli = cli_json("solve", path, "--out", tmp_path / "cli.h5", "--rom", rom.path)
    scene = softdrone.Scene.load(path)  # fresh, as the CLI: the first reduced solve
    e = scene.solve(rom=rom)
    assert e.model == cli["model"] == "rom"
    assert (e.status, e.iterations, e.residual) == (cli["status"], cli["iterations"],
                                                    cli["residual"])
    assert e.fingertips.tolist() == cli["fingertips"]
    assert e.tendon_tensions.tolist() == cli["tendon_tension_N"]
    assert e.rom == cli["rom"]
    assert e.rom["certificate_min_volume_ratio"] > 0 and not e.rom["extrapolated"]
    # A path works as well as a ReducedModel; the full model is one argument away.
    by_path = softdrone.Scene.load(path).solve(rom=str(rom.path))
    assert by_path.fingertips.tolist() == cli["fingertips"]
    full = scene.solve()
    assert full.model == "fem" and full.rom is None
    assert np.abs(full.fingertips - e.fingertips).max() < 3e-3
    e_again = scene.solve(rom=rom)
    e_again.save(tmp_path / "rom.h5")
    assert (tmp_path / "rom.h5").stat().st_size > 0


def test_reduced_jacobian_matches_differences(trained):
    path, scene, rom, _ = trained
    e = scene.solve(LENGTHS, rom=rom)
    j = e.actuator_jacobian()
    assert j.shape == (3 * scene.num_nodes, scene.num_groups)
    h = 2e-4
    for g in (2, 3):  # the flexors, which bend the fingers
        step = np.zeros(4)
        step[g] = h
        plus = scene.solve(np.array(LENGTHS) + step, rom=rom).positions.ravel()
        minus = scene.solve(np.array(LENGTHS) - step, rom=rom).positions.ravel()
        fd = (plus - minus) / (2 * h)
        assert np.linalg.norm(j[:, g] - fd) <= 0.02 * np.linalg.norm(fd), g
    stale = e
    scene.solve(LENGTHS, rom=rom)
    with pytest.raises(RuntimeError, match="solved again"):
        stale.actuator_jacobian()


def test_ik_on_the_rom_equals_cli(trained):
    path, scene, rom, _ = trained
    # A target the two facing fingertips reach without meeting: at 0,0,-0.15 the IK pulls the
    # flexors to the winch minimum (150 mm), where the fingers press into each other and the
    # full polish, which converges there too, takes about two minutes on this coarse mesh.
    code, out, err = run_cli("ik", path, "--objective", "grasp", "--target", "0,0,-0.2",
                             "--rom", rom.path, "--max-iterations", 20, "--polish", "--json",
                             check=False)
    assert code in (0, 1), err
    cli = json.loads(out)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        r = softdrone.ik(softdrone.Scene.load(path), [0, 0, -0.2], max_iterations=20, rom=rom,
                         polish=True)
    # Warned exactly when the answer's loads left the training box.
    assert any("training box" in str(w.message) for w in caught) == r.rom["extrapolated"]
    assert r.model == cli["model"] == "rom"
    assert r.status == cli["status"]
    assert r.rest_lengths_m.tolist() == cli["rest_lengths_m"]
    assert r.objective == cli["objective"] and r.objective < r.initial_objective
    assert r.rom == cli["rom"]
    # Polished on a fresh scene's solver, as the CLI's: the same full solve.
    assert {k: v for k, v in r.polish.items() if k != "solve_s"} == \
        {k: v for k, v in cli["polish"].items() if k != "solve_s"}
    assert r.polish["status"] == "converged"


def test_a_model_of_another_finger_is_refused(tmp_path, trained):
    _, _, rom, _ = trained
    stiffer = coarse_gripper(tmp_path, "stiffer.json",
                             material={"youngs_modulus": 2.0e6, "poisson_ratio": 0.25,
                                       "density": 1000})
    scene = softdrone.Scene.load(stiffer)
    with pytest.raises(ValueError, match=rom.fingerprint):
        scene.solve(rom=rom)
    message = cli_input_error("solve", stiffer, "--out", tmp_path / "x.h5", "--rom", rom.path)
    assert rom.fingerprint in message
    with pytest.raises(ValueError, match="missing.rom.h5"):
        softdrone.ReducedModel.load(tmp_path / "missing.rom.h5")
    with pytest.raises(ValueError, match="warm_start"):
        scene.solve(rom=rom, warm_start=np.zeros((scene.num_nodes, 3)))


def test_a_scene_without_design_needs_a_range(tmp_path, trained):
    _, scene, _, _ = trained
    with pytest.raises(ValueError, match="samples"):
        softdrone.train_rom(scene, tmp_path / "x.rom.h5", samples=1)
    assert not (tmp_path / "x.rom.h5").exists()


def test_options_reach_the_training(tmp_path, trained):
    _, scene, _, _ = trained
    with pytest.raises(ValueError, match="sample_time_limit_s"):
        softdrone.train_rom(scene, tmp_path / "x.rom.h5", sample_time_limit_s=0.0, **TRAINING)
    with pytest.raises(RuntimeError, match="only 0 of 2 training samples converged"):
        softdrone.train_rom(scene, tmp_path / "x.rom.h5", sample_time_limit_s=1e-6,
                            **dict(TRAINING, samples=2))
    assert not (tmp_path / "x.rom.h5").exists()


def test_the_scene_key_rom_is_the_default_and_full_overrides_it(tmp_path, trained):
    _, _, rom, _ = trained
    with_rom = coarse_gripper(tmp_path, "with_rom.json", rom=str(rom.path))
    scene = softdrone.Scene.load(with_rom)
    assert str(scene.rom) == str(rom.path)
    cli = cli_json("solve", with_rom, "--out", tmp_path / "r.h5")
    e = scene.solve()
    assert e.model == cli["model"] == "rom"
    assert e.fingertips.tolist() == cli["fingertips"]
    cli_full = cli_json("solve", with_rom, "--out", tmp_path / "f.h5", "--full")
    full = scene.solve(full=True)
    assert full.model == cli_full["model"] == "fem" and full.rom is None
    assert "--full" in cli_input_error("solve", with_rom, "--out", tmp_path / "x.h5", "--rom",
                                       rom.path, "--full")
    with pytest.raises(ValueError, match="full"):
        scene.solve(rom=rom, full=True)


def test_auto_reads_the_cached_model_of_the_scenes_finger(tmp_path, trained, monkeypatch):
    """rom="auto" is the model cached under $XDG_CACHE_HOME/softdrone/rom/<fingerprint>.h5
    (placed there by hand: no training here), as `solve --rom auto`."""
    path, _, rom, _ = trained
    cached = tmp_path / "cache" / "softdrone" / "rom" / f"{rom.fingerprint}.h5"
    cached.parent.mkdir(parents=True)
    cached.write_bytes(rom.path.read_bytes())
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    scene = softdrone.Scene.load(path)
    e = scene.solve(rom="auto")
    assert e.model == "rom"
    assert e.rom["file"] == str(cached)
    direct = softdrone.Scene.load(path).solve(rom=rom)
    np.testing.assert_array_equal(e.fingertips, direct.fingertips)
