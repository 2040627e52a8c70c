#!/usr/bin/env python3
"""Measurements of docs/python.md, run with the Python of .venv-test/ (after scripts/test):

    .venv-test/bin/python scripts/python_bench.py overhead [--repeat 9]
    .venv-test/bin/python scripts/python_bench.py study [--cases 100]
    .venv-test/bin/python scripts/python_bench.py alternate [--cases 20 --rounds 4]

overhead: the paper S well's `campbell` (10 modes, 61 speeds, no plots), the CLI binary
(a process: read, run, write the files) against drillstring.run + Result.save in a warm
interpreter (the same work in-process), alternated, medians. Also the cost of building
every DataFrame.

study: a WOB x mud-density study of the paper S well (its own 10 modes and 61 speeds,
one thread a case), serially, then on LocalCluster(n_workers=2, processes=True) (the
cluster started before the clock, its start time printed apart); the rows are checked
equal.
"""

import argparse
import itertools
import os
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

import drillstring

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "cases" / "paper_s_well.toml"


def overhead(repeat):
    cli = ROOT / "target" / "release" / "drillstring"
    cli_times, py_times, frame_times = [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(repeat + 1):
            t = time.perf_counter()
            subprocess.run([cli, "campbell", CASE, "--no-plots", "-o", f"{tmp}/cli"], check=True,
                           capture_output=True)
            c = time.perf_counter() - t
            t = time.perf_counter()
            result = drillstring.run(drillstring.Case.from_file(CASE), "campbell")
            result.save(f"{tmp}/py")
            p = time.perf_counter() - t
            t = time.perf_counter()
            for name in result.tables:
                result.table(name)
            f = time.perf_counter() - t
            if i:  # the first pair warms the caches
                cli_times.append(c)
                py_times.append(p)
                frame_times.append(f)
    c, p, f = (statistics.median(x) for x in (cli_times, py_times, frame_times))
    print(f"load average {os.getloadavg()[0]:.1f}; {repeat} runs each, medians")
    print(f"CLI campbell --no-plots            {c:.3f} s  (min {min(cli_times):.3f})")
    print(f"Python run + save                  {p:.3f} s  (min {min(py_times):.3f})")
    print(f"overhead                           {100 * (p - c) / c:+.1f} %  (of the minima {100 * (min(py_times) - min(cli_times)) / min(cli_times):+.1f} %)")
    print(f"every DataFrame built              {f:.3f} s")


def study(n):
    import distributed
    import pandas as pd

    side = int(round(n ** 0.5))
    wobs = [20e3 + i * (35e3 / (side - 1)) for i in range(side)]
    rhos = [1000.0 + i * (600.0 / (side - 1)) for i in range(side)]
    base = drillstring.Case.from_file(CASE)
    cases = [base.replace({"loads": {"wob": w}, "fluid": {"density": r}}) for w, r in itertools.product(wobs, rhos)]
    print(f"load average {os.getloadavg()[0]:.1f}; {len(cases)} cases")
    t = time.perf_counter()
    serial = drillstring.study(cases)
    ts = time.perf_counter() - t
    print(f"serial                              {ts:.1f} s")
    t = time.perf_counter()
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        client.wait_for_workers(2)
        start = time.perf_counter() - t
        t = time.perf_counter()
        frame = drillstring.study(cases, client=client)
        td = time.perf_counter() - t
    print(f"LocalCluster(2) start               {start:.1f} s")
    print(f"LocalCluster(2) study               {td:.1f} s   speed-up {ts / td:.2f}x ({ts / (td + start):.2f}x with the start)")
    print(f"median seconds a case: serial {serial['time_s'].median():.2f}, on the cluster {frame['time_s'].median():.2f}"
          f" (equal on two free cores; larger when other work takes the cores)")
    print(f"cases running at once on the cluster (sum of case times / wall): {frame['time_s'].sum() / td:.2f}")
    print(f"median CPU seconds a case: serial {serial['cpu_s'].median():.2f}, on the cluster {frame['cpu_s'].median():.2f}")
    times = ["time_s", "cpu_s"]
    pd.testing.assert_frame_equal(serial.drop(columns=times), frame.drop(columns=times), check_exact=True)
    print(f"rows equal; failed cases: {int(serial['error'].notna().sum())}")
    print(f"load average {os.getloadavg()[0]:.1f}")


def alternate(n, rounds):
    """The same comparison in short blocks, serial and cluster alternated, so that both
    see the same average load of a shared machine."""
    import distributed

    base = drillstring.Case.from_file(CASE)
    cases = [base.replace({"loads": {"wob": 20e3 + 35e3 * i / max(n - 1, 1)}}) for i in range(n)]
    serial = cluster_time = 0.0
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        client.wait_for_workers(2)
        drillstring.study(cases[:2], client=client)  # workers import the package
        for r in range(rounds):
            t = time.perf_counter()
            drillstring.study(cases)
            s = time.perf_counter() - t
            t = time.perf_counter()
            drillstring.study(cases, client=client)
            c = time.perf_counter() - t
            serial, cluster_time = serial + s, cluster_time + c
            print(f"round {r + 1}: serial {s:.1f} s, LocalCluster(2) {c:.1f} s, {s / c:.2f}x; load {os.getloadavg()[0]:.1f}")
    print(f"{rounds} x {n} cases: serial {serial:.1f} s, LocalCluster(2) {cluster_time:.1f} s, speed-up {serial / cluster_time:.2f}x")


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("what", choices=["overhead", "study", "alternate"])
    parser.add_argument("--rounds", type=int, default=4)
    parser.add_argument("--repeat", type=int, default=9)
    parser.add_argument("--cases", type=int, default=100)
    args = parser.parse_args()
    if args.what == "overhead":
        overhead(args.repeat)
    elif args.what == "study":
        study(args.cases)
    else:
        alternate(args.cases, args.rounds)
