#!/usr/bin/env python3
"""scripts/bench_table.py on tests/data/bench: fresh rows, baselines, status, one table per area."""
import json
import pathlib
import subprocess
import sys
import tempfile
import unittest

# Usage: bench_table_test.py [SOURCE_DIR] (default: this file's repository).
SOURCE = pathlib.Path(sys.argv.pop(1) if len(sys.argv) > 1 else pathlib.Path(__file__).parents[2])
SCRIPT = SOURCE / "scripts" / "bench_table.py"
DATA = SOURCE / "tests" / "data" / "bench"


def run(*args):
    return subprocess.run([sys.executable, str(SCRIPT), *args], check=True, capture_output=True,
                          text=True).stdout


class BenchTable(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        with tempfile.TemporaryDirectory(prefix="softdrone_bench_table_") as tmp:
            out = pathlib.Path(tmp) / "BENCHMARKS.md"
            run("--results", str(DATA), "--write", str(out))
            cls.text = out.read_text()
        cls.lines = cls.text.splitlines()

    def row(self, what):
        rows = [l for l in self.lines if l.startswith(f"| {what} |")]
        self.assertEqual(len(rows), 1, what)
        return [c.strip() for c in rows[0].strip("|").split(" | ")]

    def test_fresh_median_and_met_target(self):
        self.assertEqual(self.row("minimum-snap trajectory, 2 segments, 4 outputs"), [
            "minimum-snap trajectory, 2 segments, 4 outputs",
            "`build/bench/bench_trajectory --benchmark_filter='^BM_MinSnap/2(/\\|$)'`",
            "8.5 us wall / 4.2 us CPU (median of 3)", "<= 20 us", "met",
            "AMD EPYC, 2 CPUs, load 1.5", "2026-12-17"])

    def test_missed_target(self):
        row = self.row("minimum-snap trajectory, 10 segments")
        self.assertEqual(row[2:5], ["250 us wall / 200 us CPU (median of 3)", "<= 200 us", "not met"])

    def test_single_run_and_failed_run(self):
        self.assertEqual(self.row("min-snap KKT cross-check, 2 segments (reference only)")[2],
                         "245 us wall / 75 us CPU (one run)")
        row = self.row("min-snap KKT cross-check, 10 segments (reference only)")
        self.assertEqual(row[2:5], ["failed: did not converge", "", "failed"])

    def test_rows_without_a_fresh_run_keep_their_baseline(self):
        row = self.row("geometric controller step + rotor allocation")
        self.assertEqual(row[2:], ["689 ns wall / 254 ns CPU (median of 5, load 5.6-6.0)", "<= 1 us",
                                   "met", "shared 2-vCPU VM, 2 x 2.1 GHz (sessions 1-4)",
                                   "2026-12-13 (baseline)"])
        cli = self.row("FEM reach sweep, one P2 Design 2 finger, 30 steps (timed CLI run)")
        self.assertIn("softdrone reach geometry/design2.json --model fem", cli[1])
        self.assertEqual(cli[4], "not met")

    def test_one_table_per_area(self):
        areas = [l for l in self.lines if l.startswith("## ")]
        headers = [l for l in self.lines if l.startswith("| what | command | figure |")]
        targets = json.loads((SOURCE / "bench" / "targets.json").read_text())
        self.assertEqual(areas, ["## " + a["area"] for a in targets["areas"]])
        self.assertEqual(len(headers), len(areas))

    def test_filter_of_a_program(self):
        self.assertEqual(run("--filter", "bench_trajectory").strip(),
                         "^(BM_MinSnap/2|BM_MinSnap/10|BM_MinSnapKkt/2|BM_MinSnapKkt/10)(/|$)")


if __name__ == "__main__":
    unittest.main()
