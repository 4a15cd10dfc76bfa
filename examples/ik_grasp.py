#!/usr/bin/env python3
"""Tendon IK from Python: the rest lengths that bring Design 2's fingertips around a target, on
the FEM equilibrium of a gripper scene, then the equilibrium there and a plot of the fingertips.

    PYTHONPATH=build/python /usr/bin/python3 examples/ik_grasp.py --out results/ik
    (--quick: one finger on a coarse linear mesh)
"""
import argparse
import json
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import softdrone  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]


def quick_scene(directory):
    """One Design 2 finger, 12 mm linear tets (the tests' resolution)."""
    scene = json.loads((ROOT / "geometry" / "design2_scene.json").read_text())
    scene["mesh"] = {"design": str(ROOT / "geometry" / "design2.json"), "fingers": [0],
                     "edge_length_m": 0.012}
    scene["element_order"] = 1
    path = directory / "quick_scene.json"
    path.write_text(json.dumps(scene))
    return path


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scene", type=pathlib.Path, default=ROOT / "geometry" / "design2_scene.json")
    parser.add_argument("--target", type=float, nargs=3, default=[0.2, 0.0, -0.15], help="m")
    parser.add_argument("--objective", default="grasp")
    parser.add_argument("--out", required=True, type=pathlib.Path)
    parser.add_argument("--quick", action="store_true", help="coarse, for tests")
    a = parser.parse_args()
    a.out.mkdir(parents=True, exist_ok=True)

    scene = softdrone.Scene.load(quick_scene(a.out) if a.quick else a.scene)
    target = np.array(a.target)
    r = softdrone.ik(scene, target, objective=a.objective)
    print(r.report)
    print("rest lengths (m):", np.array2string(r.rest_lengths_m, precision=5))
    e = scene.solve(r.rest_lengths_m)  # the equilibrium at l*, whole mesh
    print(f"equilibrium: {e.status}, fingertips (m):\n{e.fingertips}")

    fig, ax = plt.subplots(figsize=(5, 4))
    rest = scene.solve()
    ax.plot(rest.positions[:, 0], rest.positions[:, 2], ",", color="0.8", label="scene's lengths")
    ax.plot(e.positions[:, 0], e.positions[:, 2], ",", color="C0", label="IK lengths")
    ax.plot(e.fingertips[:, 0], e.fingertips[:, 2], "o", color="C1", label="fingertips")
    ax.plot(target[0], target[2], "x", color="k", ms=10, label="target")
    ax.set(xlabel="x (m)", ylabel="z (m)", aspect="equal", title=f"IK ({a.objective})")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(a.out / "ik.png", dpi=120)
    (a.out / "ik.json").write_text(json.dumps({
        "status": r.status, "rest_lengths_m": r.rest_lengths_m.tolist(),
        "objective": r.objective, "fingertips": e.fingertips.tolist()}, indent=2))
    print(f"wrote {a.out / 'ik.png'} and {a.out / 'ik.json'}")


if __name__ == "__main__":
    main()
