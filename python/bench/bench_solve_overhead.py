#!/usr/bin/env python3
"""The binding's overhead: Scene.solve from Python against the C++ call it wraps
(EquilibriumSolver::solve on the same solver, timed in C++ by softdrone._timed_cpp_solves),
interleaved on one scene so that both see the same machine load; and, free of the solve's own
variation, the time a Scene.solve call spends outside EquilibriumSolver::solve (wall time minus
the solve's own solve_s: argument conversion, options, copying the answer out). Prints the
medians and the overhead; exit 1 if the median overhead exceeds --max-overhead.

    PYTHONPATH=build/python /usr/bin/python3 python/bench/bench_solve_overhead.py [SCENE]
    (default: one Design 2 finger, 8 mm 10-node tets, the shipped scene's rest lengths)
"""
import argparse
import json
import pathlib
import statistics
import sys
import tempfile
import time

import softdrone

ROOT = pathlib.Path(__file__).resolve().parents[2]


def one_finger_scene(directory):
    scene = json.loads((ROOT / "geometry" / "design2_scene.json").read_text())
    scene["mesh"] = {"design": str(ROOT / "geometry" / "design2.json"), "fingers": [0]}
    path = pathlib.Path(directory) / "one_finger.json"
    path.write_text(json.dumps(scene))
    return path


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scene", nargs="?", type=pathlib.Path)
    parser.add_argument("--repetitions", type=int, default=5, help="of each, interleaved")
    parser.add_argument("--max-overhead", type=float, default=0.05)
    a = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="softdrone_bench_") as tmp:
        scene = softdrone.Scene.load(a.scene or one_finger_scene(tmp))
    python_s, cpp_s, outside_s = [], [], []
    scene.solve()  # warm up both: the first solve analyses the pattern
    for _ in range(a.repetitions):
        start = time.perf_counter()
        e = scene.solve()
        python_s.append(time.perf_counter() - start)
        outside_s.append(python_s[-1] - e.solve_s)
        cpp_s += softdrone._timed_cpp_solves(scene, 1)
    py_median, cpp_median = statistics.median(python_s), statistics.median(cpp_s)
    overhead = py_median / cpp_median - 1.0
    outside = statistics.median(outside_s)
    print(json.dumps({"nodes": scene.num_nodes, "status": e.status, "iterations": e.iterations,
                      "python_s": python_s, "cpp_s": cpp_s, "python_median_s": py_median,
                      "cpp_median_s": cpp_median, "overhead": overhead,
                      "outside_solve_median_s": outside,
                      "outside_solve_fraction": outside / cpp_median}, indent=2))
    return 0 if overhead <= a.max_overhead else 1


if __name__ == "__main__":
    sys.exit(main())
