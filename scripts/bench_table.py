#!/usr/bin/env python3
"""BENCHMARKS.md from Google Benchmark JSON files and bench/targets.json (standard library only).

  bench_table.py --programs                 programs named in the targets file
  bench_table.py --filter PROGRAM           the --benchmark_filter regex of PROGRAM's rows
  bench_table.py [--results DIR] [--write F]  the tables (stdout, or F rewritten)

DIR holds one <program>.json per bench program (scripts/bench.sh writes them). A row's figure is
the median over repetitions of a fresh run; rows without one keep their baseline (marked with
its date and machine), and so do timed CLI rows (no benchmark).
"""
import argparse
import json
import pathlib
import re
import statistics
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
UNITS = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
# Name components Google Benchmark appends to a benchmark's own name.
SUFFIX = re.compile(r"^(real_time|process_time|manual_time|iterations:\d+|repeats:\d+|"
                    r"min_time:[0-9.]+|threads:\d+)$")

HEADER = """# Benchmarks

What the programs in `bench/` and a few timed command-line runs measure, against the targets of
the issues. `make bench` runs every benchmark listed in `bench/targets.json` with repetitions
(`scripts/bench.sh`; JSON under `build/bench-results/`) and rewrites this file with
`scripts/bench_table.py`; figures are medians, wall / CPU. A row not re-run keeps its last
measured figure with that run's machine and date ("baseline"); timed CLI rows are re-measured by
hand with the command shown and updated in `bench/targets.json`. Machine load inflates wall times
on the shared 2-core machines; CPU times are given beside them.

Earlier measurements and their discussion are in the git history of this file; the sections
that code comments and `docs/` cite ("FEM, session 5", "FEM, low-rank tendons", "Element order
2", ...) are in its last narrative version, `git show bdf4a92:BENCHMARKS.md`.
"""


def normalize(name):
    """A benchmark's name without the suffixes the library appends."""
    parts = name.split("/")
    while len(parts) > 1 and SUFFIX.match(parts[-1]):
        parts.pop()
    return "/".join(parts)


def format_time(seconds):
    for unit in ("s", "ms", "us", "ns"):
        if seconds >= UNITS[unit] or unit == "ns":
            value = seconds / UNITS[unit]
            return f"{value:.3g} {unit}" if value < 1000 else f"{value:.0f} {unit}"
    return f"{seconds} s"


def format_rate(value):
    return f"{value:.3g}" if value < 1e4 else f"{value:.2g}".replace("e+0", "e").replace("e+", "e")


def machine_of(context):
    cpus = context.get("num_cpus", "?")
    cpu = context.get("cpu_model")
    text = f"{cpu}, {cpus} CPUs" if cpu else f"{cpus} CPUs x {context.get('mhz_per_cpu', '?')} MHz"
    load = context.get("load_avg")
    if load:
        text += f", load {load[0]:.1f}"
    return text


def load_results(directory):
    """{(program, name): measurement} from DIRECTORY/<program>.json."""
    results = {}
    for path in sorted(pathlib.Path(directory).glob("*.json")):
        data = json.loads(path.read_text())
        context = data.get("context", {})
        runs = {}
        for b in data.get("benchmarks", []):
            name = normalize(b.get("run_name", b["name"]))
            entry = runs.setdefault(name, {"median": None, "iterations": [], "error": None})
            if b.get("error_occurred"):
                entry["error"] = b.get("error_message", "error")
            elif b.get("run_type") == "aggregate":
                if b.get("aggregate_name") == "median":
                    entry["median"] = b
            else:
                entry["iterations"].append(b)
        for name, entry in runs.items():
            results[(path.stem, name)] = measurement(entry, context)
    return results


def measurement(entry, context):
    def seconds(b, key):
        return b[key] * UNITS[b.get("time_unit", "ns")]

    m = {"machine": machine_of(context), "date": context.get("date", "")[:10], "error": None}
    if entry["error"]:
        m["error"] = entry["error"]
        return m
    if entry["median"] is not None:
        b = entry["median"]
        m.update(real_time=seconds(b, "real_time"), cpu_time=seconds(b, "cpu_time"),
                 count=b.get("repetitions", len(entry["iterations"]) or 1))
    else:
        its = entry["iterations"]
        m.update(real_time=statistics.median(seconds(b, "real_time") for b in its),
                 cpu_time=statistics.median(seconds(b, "cpu_time") for b in its), count=len(its))
    return m


def escape(name):
    """NAME as a POSIX extended regex (Google Benchmark's filter syntax)."""
    return re.sub(r"([.\[\]()*+?{}|^$\\])", r"\\\1", name)


def command_of(row):
    if "command" in row:
        return row["command"]
    return f"build/bench/{row['program']} --benchmark_filter='^{escape(row['benchmark'])}(/|$)'"


def fresh_cells(row, m):
    """(figure, status) of a fresh measurement M of ROW."""
    if m["error"]:
        return f"failed: {m['error']}", "failed"
    n = m["count"]
    figure = f"{format_time(m['real_time'])} wall / {format_time(m['cpu_time'])} CPU"
    figure += f" (median of {n})" if n > 1 else " (one run)"
    status = ""
    rate = row.get("rate")
    per_second = None
    if rate:
        time = m[rate.get("time", "cpu_time")]
        per_second = rate.get("per_iteration", 1) / time if time > 0 else float("inf")
        figure += f": {format_rate(per_second)} {rate['unit']}"
    target = row.get("target", {})
    if "max_s" in target:
        status = "met" if m["real_time"] <= target["max_s"] else "not met"
    elif "min_rate" in target and per_second is not None:
        status = "met" if per_second >= target["min_rate"] else "not met"
    return figure, status


def cell(text):
    return str(text).replace("|", "\\|").replace("\n", " ")


def tables(targets, results):
    machines = targets.get("machines", {})
    out = [HEADER]
    for area in targets["areas"]:
        out.append(f"## {area['area']}\n")
        out.append("| what | command | figure | target | status | machine | date |")
        out.append("| --- | --- | --- | --- | --- | --- | --- |")
        for row in area["rows"]:
            m = results.get((row.get("program"), row.get("benchmark")))
            if m is not None:
                figure, status = fresh_cells(row, m)
                machine, date = m["machine"], m["date"]
            else:
                base = row["baseline"]
                figure, status = base["figure"], base.get("status", "")
                machine = machines.get(base["machine"], base["machine"])
                date = f"{base['date']} (baseline)"
            target = row.get("target", {}).get("text", "")
            cells = [row["what"], f"`{command_of(row)}`", figure, target, status, machine, date]
            out.append("| " + " | ".join(cell(c) for c in cells) + " |")
        out.append("")
    return "\n".join(out)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--targets", default=str(ROOT / "bench" / "targets.json"))
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--programs", action="store_true")
    group.add_argument("--filter", metavar="PROGRAM")
    parser.add_argument("--results", metavar="DIR", help="the <program>.json files (default: none)")
    parser.add_argument("--write", metavar="FILE", help="rewrite FILE instead of printing")
    args = parser.parse_args(argv)
    targets = json.loads(pathlib.Path(args.targets).read_text())
    rows = [r for a in targets["areas"] for r in a["rows"] if "benchmark" in r]
    if args.programs:
        print(" ".join(dict.fromkeys(r["program"] for r in rows)))
        return 0
    if args.filter:
        names = [escape(r["benchmark"]) for r in rows if r["program"] == args.filter]
        if not names:
            print(f"bench_table.py: no rows for {args.filter}", file=sys.stderr)
            return 2
        print(f"^({'|'.join(names)})(/|$)")
        return 0
    text = tables(targets, load_results(args.results) if args.results else {})
    if args.write:
        target = pathlib.Path(args.write)
        temporary = target.with_name(f".{target.name}.tmp")
        temporary.write_text(text)
        temporary.replace(target)  # atomic, like every result file
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
