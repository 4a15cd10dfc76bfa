"""softdrone.study: the table and summary `softdrone study run --json` gives for the same study,
the progress callback, stopping and resuming."""
import json

import numpy as np
import pytest

import softdrone
from conftest import DESIGN2, cli_json


def small_study(directory):
    """Segment splits of Design 2 on a 3 x 3 grid, kinematic (as studies/segment_ratios.json)."""
    study = {
        "name": "small_split", "base_design": str(DESIGN2), "model": "kinematic",
        "parameters": [{"name": "segment_split.proximal", "min": 0.2, "max": 0.6, "levels": 3},
                       {"name": "segment_split.distal", "min": 0.1, "max": 0.3, "levels": 3}],
        "sampling": {"method": "grid"},
        "metrics": ["workspace_m2", "longest_rigid_segment_m"],
        "kinematic": {"reach_samples": 50}, "time_limit_s": 10,
    }
    path = directory / "study.json"
    path.write_text(json.dumps(study))
    return path


def same_rows(a, b):
    assert a["columns"] == b["columns"] and a["status"] == b["status"]
    np.testing.assert_array_equal(a["index"], b["index"])
    np.testing.assert_array_equal(a["values"], b["values"])  # NaN equals NaN here


def test_run_equals_cli(tmp_path):
    study = small_study(tmp_path)
    cli = cli_json("study", "run", study, "--out", tmp_path / "cli.h5")
    calls = []
    mine = softdrone.study.run(study, tmp_path / "py.h5",
                               progress=lambda done, pending: calls.append((done, pending)))
    for key in ["status", "shard", "shard_samples", "existing_rows", "evaluated_rows", "ok",
                "infeasible", "timeout", "failed"]:
        assert mine[key] == cli[key], key
    assert calls == [(k, 9) for k in range(1, 10)]
    table = softdrone.study.read_table(tmp_path / "py.h5")
    same_rows(table, softdrone.study.read_table(tmp_path / "cli.h5"))
    assert table["values"].shape == (9, len(table["columns"]))
    assert table["values"].dtype == np.float64 and table["index"].dtype == np.int64


def test_stop_and_resume(tmp_path):
    study = small_study(tmp_path)
    out = tmp_path / "t.h5"
    first = softdrone.study.run(study, out, threads=1, progress=lambda done, pending: done < 3)
    assert first["status"] == "incomplete" and first["evaluated_rows"] == 3
    second = softdrone.study.run(study, out)
    assert second["status"] == "complete" and second["existing_rows"] == 3
    assert second["evaluated_rows"] == 6
    softdrone.study.run(study, tmp_path / "whole.h5")
    same_rows(softdrone.study.read_table(out), softdrone.study.read_table(tmp_path / "whole.h5"))


def test_callback_errors_and_bad_input_propagate(tmp_path):
    study = small_study(tmp_path)

    def fail(done, pending):
        raise ZeroDivisionError("from the callback")
    with pytest.raises(ZeroDivisionError, match="from the callback"):
        softdrone.study.run(study, tmp_path / "t.h5", progress=fail)
    with pytest.raises(ValueError, match="shard"):
        softdrone.study.run(study, tmp_path / "u.h5", shard="3/2")
