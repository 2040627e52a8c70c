#!/usr/bin/env python3
"""Write the survey CSVs of the two reconstructed paper wells (MODEL.md section 11).

Run from anywhere:   python3 scripts/make_surveys.py
Writes:              cases/paper_s_well_survey.csv, cases/paper_3d_well_survey.csv

Each CSV has the header `md,inc,azi` (m, degrees, degrees). The program joins consecutive
stations by minimum-curvature arcs, so a station is placed at every MD where the
curvature changes; inside a constant-rate build or drop at fixed azimuth, extra stations
with linearly varying inclination lie on the same circular arc and change nothing.

Standard library only; the numbers are written with at most 10 significant decimals,
and every value in these wells is exact in that form (multiples of 1.5 degrees).
"""

import csv
import os

CASES = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "cases")


def fmt(x):
    """Short, exact text for a number such as 600.0 or 4.5."""
    text = f"{x:.10f}".rstrip("0").rstrip(".")
    return text if text not in ("", "-0") else "0"


def ramp(md_from, md_to, step, inc_from, inc_to, azi_from, azi_to):
    """Stations every `step` metres from md_from to md_to (both included), with
    inclination and azimuth varying linearly with MD."""
    n = round((md_to - md_from) / step)
    assert abs(md_from + n * step - md_to) < 1e-9, "the ramp must fit a whole number of steps"
    out = []
    for k in range(n + 1):
        x = k / n
        out.append((
            md_from + k * step,
            inc_from + (inc_to - inc_from) * x,
            azi_from + (azi_to - azi_from) * x,
        ))
    return out


def s_well():
    """2D S well: vertical to 300 m; build 3 deg/30 m to 30 deg at 600 m (azimuth 0);
    hold to 1100 m; drop 2 deg/30 m to vertical at 1550 m; vertical to 2000 m."""
    stations = [(0.0, 0.0, 0.0)]
    stations += ramp(300.0, 600.0, 30.0, 0.0, 30.0, 0.0, 0.0)     # build, 10 x 3 deg
    stations += ramp(1100.0, 1550.0, 30.0, 30.0, 0.0, 0.0, 0.0)   # drop, 15 x 2 deg
    stations.append((2000.0, 0.0, 0.0))
    return stations


def well_3d():
    """3D well: vertical to 200 m; build 3 deg/30 m and turn together, inclination 0 -> 60
    deg and azimuth 0 -> 90 deg linearly with MD, stations every 30 m, to 800 m; hold
    (60 deg, 90 deg) to 2000 m."""
    stations = [(0.0, 0.0, 0.0)]
    stations += ramp(200.0, 800.0, 30.0, 0.0, 60.0, 0.0, 90.0)    # 20 x (3 deg, 4.5 deg)
    stations.append((2000.0, 60.0, 90.0))
    return stations


def write(name, stations, comment):
    path = os.path.normpath(os.path.join(CASES, name))
    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["md", "inc", "azi"])
        for md, inc, azi in stations:
            w.writerow([fmt(md), fmt(inc), fmt(azi)])
    mds = [s[0] for s in stations]
    assert mds[0] == 0.0 and all(b > a for a, b in zip(mds, mds[1:]))
    print(f"{path}: {len(stations)} stations ({comment})")


if __name__ == "__main__":
    os.makedirs(CASES, exist_ok=True)
    write("paper_s_well_survey.csv", s_well(), "MODEL.md 11, 2D S well")
    write("paper_3d_well_survey.csv", well_3d(), "MODEL.md 11, 3D well")
