#!/usr/bin/env python3
"""Truncation study of the pseudo-modal reduction on the paper's two wells.

Run from the repository root (after `cargo build --release`, which it runs itself):

    python3 scripts/truncation_study.py

For each well and each basis size N in 10, 20, 50, 100 it runs

    target/release/drillstring campbell CASE -o out/reproduction/truncation/WELL/nN --no-plots --modes N

and tabulates, per N: the frequencies at 0 rpm and at 300 rpm of the lowest tracks and of
the first T and L tracks (a track is matched across N by its frequency at 0 rpm, which
does not depend on N: the basis modes are the same eigenpairs), the instability onset
(`summary.json` `instability_onset_rpm`), the number of unstable ranges, the number of
tracks whose frequency reaches 0 Hz (a real root), the largest basis frequency and the
wall-clock time of the run. The Markdown table replaces the block between
`<!-- truncation:begin -->` and `<!-- truncation:end -->` in docs/paper-reproduction.md
(and is also written to out/reproduction/truncation_study.md).

Standard library only.
"""

import csv
import json
import os
import subprocess
import sys
import time
from collections import defaultdict

from docblock import replace_block

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir))
BIN = os.path.join(ROOT, "target", "release", "drillstring")
OUT = os.path.join(ROOT, "out", "reproduction", "truncation")
DOC = os.path.join(ROOT, "docs", "paper-reproduction.md")
WELLS = [("paper_s_well", "S well"), ("paper_3d_well", "3D well")]
SIZES = [10, 20, 50, 100]
LOWEST = 6  # lowest tracks shown (by frequency at rest)
BEGIN, END = "<!-- truncation:begin -->", "<!-- truncation:end -->"


def run(case, n):
    out = os.path.join(OUT, case, f"n{n}")
    cmd = [BIN, "campbell", os.path.join(ROOT, "cases", case + ".toml"), "-o", out,
           "--no-plots", "--modes", str(n)]
    t0 = time.monotonic()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    wall = time.monotonic() - t0
    tracks = defaultdict(dict)  # track -> speed -> row
    with open(os.path.join(out, "campbell.csv"), newline="") as f:
        for r in csv.DictReader(f):
            tracks[int(r["track"])][float(r["speed_rpm"])] = r
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    return {"tracks": tracks, "summary": summary, "wall": wall}


def f_at(rows, rpm):
    return float(rows[rpm]["frequency_hz"])


def match(res, f0_ref):
    """The track of `res` whose frequency at rest is nearest f0_ref (relative 1e-4)."""
    best = min(res["tracks"], key=lambda t: abs(f_at(res["tracks"][t], 0.0) - f0_ref))
    f0 = f_at(res["tracks"][best], 0.0)
    return best if abs(f0 - f0_ref) <= 1e-4 * f0_ref else None


def fmt_f(x):
    return f"{x:.4f}"


def table(case, label, results):
    ref = results[max(SIZES)]
    at_rest = sorted(((f_at(rows, 0.0), t, rows[0.0]["kind"]) for t, rows in ref["tracks"].items()))
    chosen = at_rest[:LOWEST]
    for kind in ("T", "L"):
        first = next((x for x in at_rest if x[2] == kind), None)
        if first is not None and first not in chosen:
            chosen.append(first)
    lines = [f"**{label}** (`cases/{case}.toml`, speeds 0–600 rpm by 10 rpm). Each cell: "
             "frequency at 0 rpm / at 300 rpm (Hz), kind at 300 rpm; the track id is the one of "
             "that run (ids depend on N); \"—\": the mode is not in the basis.", "",
             "| mode at rest (N = 100) | " + " | ".join(f"N = {n}" for n in SIZES) + " |",
             "|---|" + "---|" * len(SIZES)]
    for f0, _, kind in chosen:
        cells = []
        for n in SIZES:
            res = results[n]
            t = match(res, f0)
            if t is None:
                cells.append("—")
                continue
            rows = res["tracks"][t]
            cells.append(f"{fmt_f(f_at(rows, 0.0))} / {fmt_f(f_at(rows, 300.0))} {rows[300.0]['kind']} "
                         f"(track {t})")
        lines.append(f"| {kind} {fmt_f(f0)} Hz | " + " | ".join(cells) + " |")

    def row(name, fn):
        lines.append(f"| {name} | " + " | ".join(fn(results[n]) for n in SIZES) + " |")

    def onset(res):
        v = res["summary"].get("instability_onset_rpm")
        return "none" if v is None else f"{v:.1f} rpm"

    def zero_tracks(res):
        n = sum(1 for rows in res["tracks"].values()
                if any(float(r["frequency_hz"]) == 0.0 for r in rows.values()))
        return str(n)

    row("instability onset", onset)
    row("unstable ranges", lambda r: str(r["summary"]["unstable_ranges"]))
    row("tracks reaching 0 Hz (real root) somewhere in 0–600 rpm", zero_tracks)
    row("kinds in the basis (F/T/L at rest)", lambda r: "/".join(
        str(sum(1 for rows in r["tracks"].values() if rows[0.0]["kind"] == k)) for k in "FTL"))
    row("largest basis frequency", lambda r: f"{max(r['summary']['basis_frequencies_hz']):.3f} Hz")
    row("wall time of the run", lambda r: f"{r['wall']:.1f} s")
    row("of which basis + Campbell", lambda r: "{:.1f} + {:.1f} s".format(
        r["summary"]["timings_s"].get("modal_basis", 0.0), r["summary"]["timings_s"].get("campbell", 0.0)))
    return "\n".join(lines)


def main():
    subprocess.run(["cargo", "build", "--release", "--quiet"], cwd=ROOT, check=True)
    blocks = [f"Generated by `python3 scripts/truncation_study.py` ({os.cpu_count()} cores; "
              "times are wall-clock of one `campbell --no-plots` run, static solution included)."]
    for case, label in WELLS:
        results = {}
        for n in SIZES:
            print(f"{case}: {n} modes ...", file=sys.stderr, flush=True)
            results[n] = run(case, n)
        blocks.append(table(case, label, results))
    text = "\n\n".join(blocks)
    os.makedirs(os.path.dirname(OUT), exist_ok=True)
    with open(os.path.join(os.path.dirname(OUT), "truncation_study.md"), "w") as f:
        f.write(text + "\n")
    if not replace_block(DOC, BEGIN, END, text, ROOT):
        print(text)


if __name__ == "__main__":
    main()
