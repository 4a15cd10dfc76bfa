"""stability() and stability_study(): the objects of `softdrone stability --json` for the same
inputs (keyword values as the flags, a config file beneath them), the simulations as columns,
and bad input."""
import json

import numpy as np
import pytest

import softdrone
from conftest import SOURCE_DIR, cli_input_error, cli_json

FLAGS = {"k_v": "--kv", "k_r": "--kr", "k_omega": "--kw", "mass": "--mass",
         "inertia": "--inertia", "m_L": "--mL", "theta_d": "--theta-d", "theta0": "--theta0",
         "duration": "--duration", "load": "--load"}


def cli_args(**values):
    return [a for k, v in values.items() for a in (FLAGS[k], v)]


@pytest.mark.parametrize("values", [
    {},
    {"k_v": 5.6, "k_r": 8.81, "k_omega": 2.54, "mass": 1.0, "inertia": 0.08, "load": "soft:0.5",
     "theta_d": 0.6, "theta0": -0.4, "duration": 4.0},
    {"k_r": 2.0, "load": "soft:1.5", "duration": 3.0},
])
def test_equals_cli(values):
    r = softdrone.stability(**values)
    cli = cli_json("stability", *cli_args(**values))
    assert r.report == cli
    assert r.ok == (r.status == "ok")
    assert r.report["load"] == cli["load"]


def test_config_file_beneath_keyword_values(tmp_path):
    # A table load relative to the config file, and a gain the keyword replaces.
    config = tmp_path / "gains.json"
    table = SOURCE_DIR / "studies" / "theorem2" / "destabilizing.json"
    config.write_text(json.dumps({"k_v": 6.0, "k_r": 80.0, "k_omega": 1.0, "mass": 1.9,
                                  "inertia": 0.08, "duration": 3.0, "load": f"table:{table}"}))
    r = softdrone.stability(config, k_r=40.0)
    cli = cli_json("stability", "--config", config, "--kr", 40.0)
    assert r.report == cli
    assert r.report["params"]["k_r"] == 40.0 and r.report["params"]["k_v"] == 6.0


def test_simulations_as_columns():
    r = softdrone.stability(k_r=8.81, k_omega=2.54, duration=2.0)
    for trace in (r.attitude, r.coupled):
        t = trace["t"]
        assert t.dtype == np.float64 and t.ndim == 1 and len(t) > 10
        assert np.all(np.diff(t) > 0) and t[-1] == pytest.approx(2.0)
        for name in ("theta", "omega", "evx", "evz", "theta_d", "e_r", "load_torque", "v_theta"):
            assert trace[name].shape == t.shape
        assert trace["status"] == "ok"
    # The attitude loop holds theta_d and its V_theta never rises (the report's own check).
    assert np.ptp(r.attitude["theta_d"]) == 0.0
    assert r.report["V_monotone"] == bool(np.all(np.diff(r.attitude["v_theta"]) <= 1e-9))


def test_bad_input_names_the_field(tmp_path):
    with pytest.raises(ValueError, match="k_omega"):
        softdrone.stability(k_omega=0.0)
    with pytest.raises(ValueError, match="theta_d"):
        softdrone.stability(theta_d=2.0)
    assert "k_omega (--kw)" in cli_input_error("stability", "--kw", "0")
    config = tmp_path / "bad.json"
    config.write_text(json.dumps({"k_v": -1.0}))
    with pytest.raises(ValueError, match=r"bad\.json.*k_v"):
        softdrone.stability(config)
    with pytest.raises(ValueError, match="load"):
        softdrone.stability(load="springy")


def test_study_equals_cli(tmp_path):
    study = tmp_path / "study.json"
    study.write_text(json.dumps({
        "duration": 2.0, "k_r_scale": [0.5, 1.0], "theta_d": [0.3], "loads": ["rigid", "soft:1"],
        "plots": False,
        "cases": [{"name": "preprototype", "k_v": 5.6, "k_r": 8.81, "k_omega": 2.54,
                   "mass": 1.0, "inertia": 0.08, "m_L": 0.02}]}))
    summary = softdrone.stability_study(study, tmp_path / "py")
    cli = cli_json("stability", "--study", study, "--out", tmp_path / "cli")
    assert summary["runs"] == cli["runs"] == 4
    assert {k: v for k, v in summary.items() if k != "out"} == \
        {k: v for k, v in cli.items() if k != "out"}
    assert (tmp_path / "py" / "summary.csv").read_text() == \
        (tmp_path / "cli" / "summary.csv").read_text()
