"""The examples/ scripts run headless on coarse settings and write what they say."""
import csv
import json
import math
import os
import subprocess
import sys

import softdrone
from conftest import SOURCE_DIR


def run_example(name, out):
    env = dict(os.environ, MPLBACKEND="Agg")
    done = subprocess.run([sys.executable, SOURCE_DIR / "examples" / name, "--quick",
                           "--out", out], capture_output=True, text=True, env=env)
    assert done.returncode == 0, done.stderr


def test_sweep_joint1_angle(tmp_path):
    run_example("sweep_joint1_angle.py", tmp_path)
    rows = list(csv.DictReader(open(tmp_path / "sweep.csv")))
    assert [float(r["joint1_wedge_angle_deg"]) for r in rows] == [70, 110]
    for r in rows:
        assert r["status"] == "ok"
        assert float(r["fingertip_stiffness_n_per_m"]) > 0
        assert 0 < float(r["final_reach_m"]) < 0.25
    assert (tmp_path / "sweep.png").stat().st_size > 10000


def test_ik_grasp(tmp_path):
    run_example("ik_grasp.py", tmp_path)
    result = json.loads((tmp_path / "ik.json").read_text())
    scene = softdrone.Scene.load(tmp_path / "quick_scene.json")
    e = scene.solve(result["rest_lengths_m"])  # the lengths the example reports: its fingertips
    assert e.fingertips.tolist() == result["fingertips"]
    assert math.isfinite(result["objective"])
    assert (tmp_path / "ik.png").stat().st_size > 10000
