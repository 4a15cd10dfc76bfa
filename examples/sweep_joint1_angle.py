#!/usr/bin/env python3
"""A custom sweep with the softdrone Python module: the joint-1 cutout (wedge) angle of Design 2,
with the FEM reach sweep of each variant and its fingertip stiffness, plotted with matplotlib.

    PYTHONPATH=build/python /usr/bin/python3 examples/sweep_joint1_angle.py --out results/sweep
    (--quick: two angles, one step each on a coarse linear mesh, a few seconds)
"""
import argparse
import csv
import math
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import softdrone  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--design", default=ROOT / "geometry" / "design2.json")
    parser.add_argument("--out", required=True, type=pathlib.Path)
    parser.add_argument("--angles-deg", type=float, nargs="+", default=[60, 75, 90, 105, 120])
    parser.add_argument("--steps", type=int, default=10, help="FEM continuation steps")
    parser.add_argument("--edge-length-m", type=float, default=0.008)
    parser.add_argument("--element-order", type=int, default=2)
    parser.add_argument("--flexor-end-m", type=float, default=0.0,
                        help="flexor rest length at the end of each sweep (0: the winch limit)")
    parser.add_argument("--quick", action="store_true", help="coarse, for tests")
    a = parser.parse_args()
    if a.quick:
        a.angles_deg, a.steps, a.edge_length_m, a.element_order = [70, 110], 1, 0.016, 1
        a.flexor_end_m = 0.19
    a.out.mkdir(parents=True, exist_ok=True)

    base = softdrone.Design.load(a.design)
    rows, sweeps = [], []
    for angle in a.angles_deg:
        design = base.with_parameters({"joints[0].wedge_angle_deg": angle})
        r = softdrone.reach(design, steps=a.steps, edge_length_m=a.edge_length_m,
                            element_order=a.element_order, fingertip_stiffness=True,
                            flexor_rest_length_end_m=a.flexor_end_m)
        sweeps.append((angle, r))
        rows.append({"joint1_wedge_angle_deg": angle, "status": r.status,
                     "stop_reason": r.stop_reason, "final_reach_m": r.reach_m[-1],
                     "final_joint1_deg": math.degrees(r.final_joint1_rad),
                     "workspace_m2": r.workspace_m2,
                     "fingertip_stiffness_n_per_m": r.fingertip_stiffness_n_per_m})
        print(f"wedge {angle:5.1f} deg: {r.status}, reach {r.reach_m[-1]:.4f} m at joint 1 "
              f"{math.degrees(r.final_joint1_rad):.1f} deg, stiffness "
              f"{r.fingertip_stiffness_n_per_m:.2f} N/m")

    with open(a.out / "sweep.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)

    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    for angle, r in sweeps:
        left.plot(np.degrees(r.joint_angles_rad[:, 0]), r.reach_m * 1e3, "o-",
                  label=f"{angle:g} deg")
    left.set(xlabel="equivalent joint-1 angle (deg)", ylabel="reach (mm)",
             title="FEM reach per joint-1 wedge angle")
    left.legend()
    right.plot(a.angles_deg, [r["fingertip_stiffness_n_per_m"] for r in rows], "s-")
    right.set(xlabel="joint-1 wedge angle (deg)", ylabel="fingertip stiffness (N/m)",
              title="straight-finger stiffness")
    fig.tight_layout()
    fig.savefig(a.out / "sweep.png", dpi=120)
    print(f"wrote {a.out / 'sweep.csv'} and {a.out / 'sweep.png'}")


if __name__ == "__main__":
    main()
