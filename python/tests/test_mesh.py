"""mesh(): the same mesh as `softdrone mesh --json` for the same design and options, as numpy
views of the documented shapes and dtypes."""
import numpy as np
import pytest

import softdrone
from conftest import DESIGN2, cli_json

EDGE = 0.012  # coarse: the test is about the binding


@pytest.fixture(scope="module")
def design2_mesh():
    return softdrone.mesh(softdrone.Design.load(DESIGN2), edge_length_m=EDGE)


def test_mesh_equals_cli(tmp_path, design2_mesh):
    cli = cli_json("mesh", DESIGN2, "--out", tmp_path, "--edge-length", EDGE)
    m = design2_mesh
    q = m.quality()
    for key in ["nodes", "tets", "volume_m3", "min_dihedral_deg", "max_dihedral_deg",
                "max_radius_edge_ratio", "min_tet_volume_m3", "tets_below_10_deg"]:
        assert q[key] == cli[key], key
    assert m.nodes.shape == (cli["nodes"], 3)
    assert m.tets.shape == (cli["tets"], 4)
    assert len(m.pins) == cli["pins"]
    assert len(m.fingertips) == cli["fingertips"]
    assert [(t["side"], t["lateral"], len(t["nodes"])) for t in m.tendons] == [
        (t["side"], t["lateral"], t["nodes"]) for t in cli["tendons"]]


def test_arrays_are_views_of_the_documented_types(design2_mesh):
    m = design2_mesh
    assert m.nodes.dtype == np.float64 and m.tets.dtype == np.int32
    assert m.pins.dtype == np.int32 and m.fingertips.dtype == np.int32
    assert all(t["nodes"].dtype == np.int32 for t in m.tendons)
    assert not m.nodes.flags.owndata and not m.nodes.flags.writeable
    assert np.shares_memory(m.nodes, m.nodes)  # the same buffer each time, not a copy
    assert m.nodes.__array_interface__["data"][0] == m.nodes.__array_interface__["data"][0]
    assert m.tets.min() == 0 and m.tets.max() == m.nodes.shape[0] - 1
    assert np.all(np.abs(m.nodes[m.pins, 0]) < 1e-12)  # pins on the mounting face x = 0


def test_quadratic_mesh_has_ten_node_tets(design2_mesh):
    q = softdrone.mesh(softdrone.Design.load(DESIGN2), edge_length_m=EDGE, element_order=2)
    assert q.tets.shape == (design2_mesh.tets.shape[0], 10)
    np.testing.assert_array_equal(q.tets[:, :4], design2_mesh.tets)
    assert q.nodes.shape[0] > design2_mesh.nodes.shape[0]
    assert len(q.pins) > len(design2_mesh.pins)


def test_bad_options_raise_value_error():
    d = softdrone.Design.load(DESIGN2)
    with pytest.raises(ValueError, match="element_order"):
        softdrone.mesh(d, edge_length_m=EDGE, element_order=3)
    with pytest.raises(ValueError, match="edge_length"):
        softdrone.mesh(d, edge_length_m=-1.0)
