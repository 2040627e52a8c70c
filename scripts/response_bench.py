#!/usr/bin/env python3
"""Timings of the forced response and the operating map (docs/forced-response.md,
"Timing" and "Operating map"; docs/performance.md), whole processes of the release CLI:

    python3 scripts/response_bench.py [--runs 7] [--threads 2] [--binary B] [--against A]

- `campbell cases/paper_s_well_response.toml --no-plots` (three excitations, 61 speeds)
  against the same case with its `[[excitations]]`, `[response]` and `[map]` tables
  taken out (what the excitations add to the Campbell run), and the `response` lap of
  its summary.json;
- `map cases/paper_s_well_response.toml --no-plots` (10 WOB values x 61 speeds).

Each command runs once to warm up, then `--runs` times; the medians are printed, with
the load average. With `--against A` (another build of the CLI) every run of B is
followed by the same run of A, and the median of the pairs' ratios B/A is printed too
(it holds when the machine's speed drifts), and the output files of the two are
compared byte for byte (summary.json aside: it holds the timings).
"""

import argparse
import filecmp
import json
import os
import re
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "cases" / "paper_s_well_response.toml"


def without_excitations(text):
    """The case text without its [[excitations]], [response] and [map] tables."""
    out, skip = [], False
    for line in text.splitlines():
        header = re.match(r"\s*\[\[?([A-Za-z_.]+)\]?\]", line)
        if header:
            skip = header.group(1) in ("excitations", "response", "map")
        if not skip:
            out.append(line)
    return "\n".join(out) + "\n"


def run(binary, args, out):
    t = time.perf_counter()
    subprocess.run([binary, *args, "-o", out], check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t


def response_lap(out):
    with open(Path(out) / "summary.json") as f:
        return json.load(f)["timings_s"].get("response", 0.0)


def same_files(a, b):
    names = sorted(p.name for p in Path(a).iterdir() if p.name != "summary.json")
    _, mismatch, errors = filecmp.cmpfiles(a, b, names, shallow=False)
    return not mismatch and not errors


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--runs", type=int, default=7)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--binary", default=str(ROOT / "target" / "release" / "drillstring"))
    p.add_argument("--against", default=None)
    a = p.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        plain = Path(tmp) / "paper_s_well_no_excitations.toml"
        plain.write_text(without_excitations(CASE.read_text()))
        # The survey file is found next to the case.
        (Path(tmp) / "paper_s_well_survey.csv").symlink_to(ROOT / "cases" / "paper_s_well_survey.csv")
        threads = ["--threads", str(a.threads)]
        commands = {
            "campbell, 3 excitations": ["campbell", str(CASE), "--no-plots", *threads],
            "campbell, no excitation": ["campbell", str(plain), "--no-plots", *threads],
            "map, 10 WOB x 61 speeds": ["map", str(CASE), "--no-plots", "--threads", str(a.threads)],
        }
        builds = [("B", a.binary)] + ([("A", a.against)] if a.against else [])
        times = {(b, c): [] for b, _ in builds for c in commands}
        laps = {b: [] for b, _ in builds}
        for i in range(a.runs + 1):
            for name, args in commands.items():
                for b, binary in builds:
                    out = f"{tmp}/{b}_{abs(hash(name))}"
                    t = run(binary, args, out)
                    if i > 0:
                        times[(b, name)].append(t)
                        if name.startswith("campbell, 3"):
                            laps[b].append(response_lap(out))
                if a.against and i == 0:
                    same = same_files(f"{tmp}/B_{abs(hash(name))}", f"{tmp}/A_{abs(hash(name))}")
                    print(f"{name}: outputs of B and A {'the same bytes' if same else 'DIFFER'}")
        print(f"load average {os.getloadavg()[0]:.2f}; {a.runs} runs, medians (s)")
        for name in commands:
            row = f"{name:26s}"
            for b, _ in builds:
                row += f"  {b}: {statistics.median(times[(b, name)]):.3f}"
            if a.against:
                ratios = [x / y for x, y in zip(times[("B", name)], times[("A", name)])]
                row += f"  B/A: {statistics.median(ratios):.3f}"
            print(row)
        for b, _ in builds:
            added = [x - y for x, y in zip(times[(b, "campbell, 3 excitations")],
                                           times[(b, "campbell, no excitation")])]
            print(f"{b}: response lap {statistics.median(laps[b]):.3f} s; "
                  f"added to the Campbell run {statistics.median(added):.3f} s")


if __name__ == "__main__":
    main()
