"""Design: the shipped designs as `softdrone design --json` describes them, typed parameters,
and bad input as ValueError with the CLI's message."""
import json
import math

import numpy as np
import pytest

import softdrone
from conftest import DESIGN2, SOURCE_DIR, cli_input_error, cli_json


@pytest.mark.parametrize("name", ["design1.json", "design2.json"])
def test_design_equals_cli(name):
    path = SOURCE_DIR / "geometry" / name
    cli = cli_json("design", path)
    d = softdrone.Design.load(path)
    assert d.name == cli["name"]
    assert d.length_m == cli["length_m"]
    assert d.metacarpal_length_m == cli["metacarpal_length_m"]
    assert d.segment_lengths_m.tolist() == cli["segment_lengths_m"]
    assert d.volume_m3 == cli["volume_m3"]
    assert d.finger_count == cli["finger_count"]
    for joint, expected in zip(d.joints, cli["joints"]):
        assert joint.position_m == expected["position_m"]
        assert joint.wedge_angle_rad * 180.0 / math.pi == expected["wedge_angle_deg"]
        assert joint.depth_m == expected["depth_m"]
        assert joint.opening_m == expected["opening_m"]


def test_shapes_and_dtypes():
    d = softdrone.Design.load(DESIGN2)
    for array, shape in [(d.segment_ratios, (4,)), (d.segment_lengths_m, (4,)),
                         (d.fingertip_point_m, (3,))]:
        assert array.shape == shape and array.dtype == np.float64
    placements = d.finger_placements()
    assert len(placements) == d.finger_count
    assert all(p.shape == (4, 4) and p.dtype == np.float64 for p in placements)


def test_parameters_follow_the_registry():
    d = softdrone.Design.load(DESIGN2)
    info = softdrone.Design.parameter_info()
    values = d.parameters()
    assert [p["name"] for p in info] == list(values)
    assert values["length_m"] == d.length_m
    assert values["segment_ratios.proximal"] == d.segment_ratios[1]
    assert d.parameter("joints[0].wedge_angle_deg") == pytest.approx(
        d.joints[0].wedge_angle_rad * 180.0 / math.pi, rel=1e-15)


def test_with_ratios_equals_the_cli_on_the_saved_file(tmp_path):
    d = softdrone.Design.load(DESIGN2)
    r = d.segment_ratios
    changed = d.with_ratios(proximal=r[1] * 1.1, distal=r[3] * 0.9)
    assert changed.segment_ratios[1] == r[1] * 1.1 and changed.segment_ratios[0] == r[0]
    assert d.segment_ratios[1] == r[1]  # a copy
    changed.save(tmp_path / "changed.json")
    cli = cli_json("design", tmp_path / "changed.json")
    assert changed.segment_lengths_m.tolist() == pytest.approx(cli["segment_lengths_m"], rel=1e-15)
    assert [j.position_m for j in changed.joints] == pytest.approx(
        [j["position_m"] for j in cli["joints"]], rel=1e-15)
    assert changed.volume_m3 == pytest.approx(cli["volume_m3"], rel=1e-14)


def test_bad_design_file_raises_the_cli_message(tmp_path):
    content = json.loads(DESIGN2.read_text())
    content["finger"]["length_m"] = -0.1
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(content))
    expected = cli_input_error("design", bad)
    with pytest.raises(ValueError) as error:
        softdrone.Design.load(bad)
    assert str(error.value) == expected
    assert "length_m" in str(error.value)


def test_bad_parameters_raise_value_error_naming_the_field():
    d = softdrone.Design.load(DESIGN2)
    with pytest.raises(ValueError, match=r"joints\[0\].wedge_angle_deg"):
        d.with_parameters({"joints[0].wedge_angle_deg": 200.0})
    with pytest.raises(ValueError, match="no_such_parameter"):
        d.with_parameters({"no_such_parameter": 1.0})
    with pytest.raises(ValueError, match="no_such_parameter"):
        d.parameter("no_such_parameter")
    with pytest.raises(ValueError, match="segment_ratios.metacarpal"):
        d.with_ratios(metacarpal=-1.0)
