"""Ctrl-C during a long solve: KeyboardInterrupt within a second, and the scene and the process
stay usable."""
import json
import os
import signal
import threading
import time

import pytest

import softdrone
from conftest import SOURCE_DIR, write_design2_scene


def interrupt_after(seconds, sent):
    def send():
        time.sleep(seconds)
        sent.append(time.monotonic())
        os.kill(os.getpid(), signal.SIGINT)
    thread = threading.Thread(target=send, daemon=True)
    thread.start()
    return thread


def test_ctrl_c_interrupts_a_full_fem_solve(tmp_path):
    # One finger at the FEM default resolution (8 mm, 10-node tets) pulled from rest to the
    # end of its winch travel: a solve of many seconds (continuation).
    path = write_design2_scene(tmp_path, edge_length_m=0.008, element_order=2,
                               rest_lengths=(0.19, 0.19, 0.15, 0.15))
    scene = softdrone.Scene.load(path)
    sent = []
    thread = interrupt_after(0.5, sent)
    started = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        scene.solve()
    stopped = time.monotonic()
    thread.join()
    assert sent, "the solve ended before the signal was sent"
    assert stopped - sent[0] < 1.0
    assert stopped - started < 2.0
    # Usable afterwards: the same scene solves a mild pull to convergence.
    e = scene.solve([0.19, 0.19, 0.2, 0.2])
    assert e.status == "converged"


def test_ctrl_c_interrupts_an_ik(tmp_path):
    scene = softdrone.Scene.load(write_design2_scene(tmp_path))  # coarse: an IK of seconds
    sent = []
    thread = interrupt_after(0.5, sent)
    with pytest.raises(KeyboardInterrupt):
        softdrone.ik(scene, [0.2, 0.0, -0.15], strategy="direct", method="nlopt")
    stopped = time.monotonic()
    thread.join()
    assert sent, "the IK ended before the signal was sent"
    assert stopped - sent[0] < 1.0


def test_ctrl_c_interrupts_a_rom_training_and_writes_nothing(tmp_path):
    scene = softdrone.Scene.load(write_design2_scene(tmp_path, fingers=(0, 2)))
    out = tmp_path / "finger.rom.h5"
    sent = []
    thread = interrupt_after(0.5, sent)
    with pytest.raises(KeyboardInterrupt):
        softdrone.train_rom(scene, out, samples=64, validation=4)
    stopped = time.monotonic()
    thread.join()
    assert sent, "the training ended before the signal was sent"
    assert stopped - sent[0] < 1.0
    assert not out.exists()


def test_ctrl_c_interrupts_a_simulation(tmp_path):
    # The shipped Lee et al. case 1 flight held for an hour of simulated time: seconds of RK4.
    spec = json.loads((SOURCE_DIR / "studies" / "sim_lee2010_case1.json").read_text())
    spec.update(duration=3600.0, control_rate_hz=50)
    spec.pop("output", None)
    path = tmp_path / "long_flight.json"
    path.write_text(json.dumps(spec))
    sent = []
    thread = interrupt_after(0.5, sent)
    with pytest.raises(KeyboardInterrupt):
        softdrone.simulate(path)
    stopped = time.monotonic()
    thread.join()
    assert sent, "the simulation ended before the signal was sent"
    assert stopped - sent[0] < 1.0


def test_ctrl_c_interrupts_a_stability_analysis_with_the_fem_load(tmp_path):
    # One FEM finger (8 mm linear tets: one body, solved on the calling thread, which polls
    # Ctrl-C) at 31 pitch angles, a solve per angle (tens of seconds); the signal after the
    # scene is meshed (CGAL: not interruptible).
    scene = write_design2_scene(tmp_path, edge_length_m=0.008)
    sent = []
    thread = interrupt_after(3.0, sent)
    with pytest.raises(KeyboardInterrupt):
        softdrone.stability(load=f"fem:{scene}", duration=2.0)
    stopped = time.monotonic()
    thread.join()
    assert sent, "the analysis ended before the signal was sent"
    assert stopped - sent[0] < 1.0
