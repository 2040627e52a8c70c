#!/usr/bin/env python3
"""Side-by-side of drillstring and ROSS (ross-rotordynamics) on one rotor.

The rotor: a uniform steel tube (OD 0.127 m, ID 0.1086 m, E 2.1e11 Pa, rho 7860 kg/m3,
nu 0.3), N elements of 1 m (N = 50, 100, 200 by default), pinned at both ends, no fluid,
no damping, 21 speeds from 0 to 2000 rpm.

For each N the script

1. writes a drillstring case (a `pipe` in a straight vertical "well" 1 m wide, gravity 0,
   contact off, explicit constraints), checks it with `drillstring check`, runs
   `drillstring modal` and `drillstring campbell --no-plots`, timed as whole processes,
   and reads `modes.csv`, `campbell.csv` and `summary.json` (`timings_s`); once with the
   default shear factor 0.9 and once with the shear factor that ROSS computes;
2. builds the same rotor in ROSS (1 m `ShaftElement`s with shear, rotary inertia and
   gyroscopic effects, the pinned ends as stiff `BearingElement`s), runs
   `run_modal(speed=0)` and `run_campbell` over the same speeds with the same number of
   frequencies, timed with `time.perf_counter`;
3. compares the six lowest frequencies at rest with each other and with the closed forms
   (Euler-Bernoulli and Timoshenko, pinned-pinned), and writes `results.md`.

Run from anywhere (the repository root is found from this file's location):

    /path/to/venv/bin/python bench/ross/compare.py [--elements 50 100 200] [--modes 12]

It needs the release binary (`cargo build --release`) and ROSS in the running Python.
It is a benchmark, not a test: nothing in CI runs it.
"""

import argparse
import contextlib
import csv
import json
import math
import os
import platform
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]

# The tube and the material (the drill pipe body of the paper's cases).
OD = 0.127
ID = 0.1086
YOUNG = 2.1e11
RHO = 7860.0
NU = 0.3
SHEAR_G = YOUNG / (2.0 * (1.0 + NU))
BETA_DEFAULT = 0.9  # drillstring's default `shear_factor`
ELEMENT_LENGTH = 1.0
HOLE = 1.0  # diameter of the straight "well": wide, contact is off anyway

SPEEDS_RPM = [100.0 * i for i in range(21)]  # 0, 100, ..., 2000 rpm
COMPARED = 6  # frequencies at rest compared (three bending pairs)
TOLERANCE = 5e-3  # the agreement asked for: 0.5 %

# Pinned ends in ROSS: bearing stiffness (N/m) of the main comparison and of the sweep
# that shows the frequencies no longer change with it.
K_BEARING = 1e12
K_SWEEP = [1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13]

# ROSS's run_modal drops every eigenvalue with |lambda| <= 0.1 rad/s (rotor_assembly.py,
# Rotor._eigen: `np.where(np.abs(evalues) > 1e-1)`), meant for rigid-body modes.
ROSS_FILTER_RAD_S = 0.1


class Failure(Exception):
    """A missing prerequisite or a failed run: reported as one message, exit status 1."""


# ---------------------------------------------------------------------------------------
# Section properties and closed forms
# ---------------------------------------------------------------------------------------


def area():
    return math.pi * (OD**2 - ID**2) / 4.0


def inertia():
    return math.pi * (OD**4 - ID**4) / 64.0


def cowper_kappa(ratio, nu):
    """Cowper's (1966) shear coefficient of a hollow circular section, m = ID/OD.

    kappa = 6 (1 + nu) (1 + m^2)^2 / ((7 + 6 nu) (1 + m^2)^2 + (20 + 12 nu) m^2);
    ROSS's ShaftElement uses it by default (`shear_method_calc="cowper"`).
    """
    m2 = ratio * ratio
    r12 = (1.0 + m2) ** 2
    return 6.0 * (1.0 + nu) * r12 / ((7.0 + 6.0 * nu) * r12 + (20.0 + 12.0 * nu) * m2)


def euler_bernoulli_hz(n, length):
    """f_n = n^2 pi / (2 L^2) sqrt(EI / (rho A)), pinned-pinned."""
    return n * n * math.pi / (2.0 * length**2) * math.sqrt(YOUNG * inertia() / (RHO * area()))


def timoshenko_hz(n, length, kappa):
    """Lowest root of the pinned-pinned Timoshenko beam (shear and rotary inertia), mode n.

    With k = n pi / L the mode u = U sin kz, psi = Psi cos kz gives
    (kGA k^2 - rho A w^2)(EI k^2 + kGA - rho I w^2) - (kGA k)^2 = 0, a quadratic in w^2:
    rho A rho I w^4 - (kGA k^2 rho I + (EI k^2 + kGA) rho A) w^2 + kGA EI k^4 = 0.
    """
    a, i = area(), inertia()
    kga = kappa * SHEAR_G * a
    k = n * math.pi / length
    qa = RHO * a * RHO * i
    qb = kga * k * k * RHO * i + (YOUNG * i * k * k + kga) * RHO * a
    qc = kga * YOUNG * i * k**4
    w2 = 2.0 * qc / (qb + math.sqrt(qb * qb - 4.0 * qa * qc))  # the smaller root, no cancellation
    return math.sqrt(w2) / (2.0 * math.pi)


def axial_fixed_free_hz(n, length):
    return (2 * n - 1) / (4.0 * length) * math.sqrt(YOUNG / RHO)


def torsion_fixed_free_hz(n, length):
    return (2 * n - 1) / (4.0 * length) * math.sqrt(SHEAR_G / RHO)


def torsion_free_free_hz(n, length):
    return n / (2.0 * length) * math.sqrt(SHEAR_G / RHO)


# ---------------------------------------------------------------------------------------
# drillstring
# ---------------------------------------------------------------------------------------


def case_toml(name, elements, beta, modes):
    length = elements * ELEMENT_LENGTH
    speeds = ", ".join(f"{s:.1f}" for s in SPEEDS_RPM)
    return f"""# Written by bench/ross/compare.py: the uniform tube of the ROSS comparison.
name = "{name}"

[well]
stations = [[0.0, 0.0, 0.0], [{length:.1f}, 0.0, 0.0]]

[[well.sections]]
bottom_md = {length:.1f}
diameter = {HOLE}
friction = 0.0

[materials.steel]
density = {RHO}
young_modulus = {YOUNG:.6e}
poisson_ratio = {NU}
shear_factor = {beta!r}

[contact]
enabled = false

[damping]
mass = 0.0
stiffness = 0.0

[loads]
gravity = 0.0

[[string]]
type = "pipe"
length = {length:.1f}
od = {OD}
id = {ID}
elements = {elements}

# Pinned ends: u, v held at both ends; w and rz held at the top only, which removes the
# rigid axial and torsional motions without any end moment.
[[constraints]]
at = "top"
dofs = ["u", "v", "w", "rz"]

[[constraints]]
at = "bit"
dofs = ["u", "v"]

[campbell]
speeds_rpm = [{speeds}]
modes = {modes}
excitation_orders = [1]
"""


def find_binary(path):
    if path is None:
        path = REPO / "target" / "release" / "drillstring"
    path = Path(path)
    if not path.is_file() or not os.access(path, os.X_OK):
        raise Failure(
            f"drillstring binary not found at {path}: run `cargo build --release` in {REPO} "
            "first, or give --binary"
        )
    return path


def run_process(args):
    """Runs a command; returns (wall seconds, stdout). Fails with its stderr."""
    start = time.perf_counter()
    proc = subprocess.run(args, capture_output=True, text=True)
    wall = time.perf_counter() - start
    if proc.returncode != 0:
        raise Failure(
            f"`{' '.join(str(a) for a in args)}` exited with {proc.returncode}:\n"
            f"{proc.stderr.strip()}"
        )
    return wall, proc.stdout


def read_modes(path):
    with open(path, newline="") as f:
        return [(float(r["frequency_hz"]), r["kind"]) for r in csv.DictReader(f)]


def read_campbell(path):
    """{speed_rpm: [(frequency_hz, kind), ...] sorted by frequency}."""
    out = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            out.setdefault(float(r["speed_rpm"]), []).append((float(r["frequency_hz"]), r["kind"]))
    for v in out.values():
        v.sort()
    return out


def run_drillstring(binary, work, elements, beta, modes, repeat, label, threads):
    """Writes and checks the case, runs `modal` and `campbell`; best wall time of `repeat`."""
    name = f"tube_{elements}_{label}"
    case = work / f"{name}.toml"
    case.write_text(case_toml(name, elements, beta, modes))
    _, check_text = run_process([binary, "check", case])
    modal_dir, camp_dir = work / f"{name}_modal", work / f"{name}_campbell"
    modal_walls, camp_walls, stages = [], [], []
    for _ in range(repeat):
        wall, _ = run_process([binary, "modal", case, "-o", modal_dir, "--no-plots"])
        modal_walls.append(wall)
        wall, _ = run_process(
            [binary, "campbell", case, "-o", camp_dir, "--no-plots", "--threads", str(threads)]
        )
        camp_walls.append(wall)
        with open(camp_dir / "summary.json") as f:
            summary = json.load(f)
        stages.append(summary["timings_s"])
    modes_at_rest = read_modes(modal_dir / "modes.csv")
    if read_modes(camp_dir / "modes.csv") != modes_at_rest:
        raise Failure(f"{name}: modes.csv of `modal` and `campbell` differ")
    return {
        "case": case,
        "check": check_text,
        "dofs": summary["dofs"],
        "nodes": summary["nodes"],
        "modes": modes_at_rest,
        "campbell": read_campbell(camp_dir / "campbell.csv"),
        "modal_wall": min(modal_walls),
        "campbell_wall": min(camp_walls),
        "stages": {key: min(t[key] for t in stages) for key in stages[0]},
        "warnings": summary.get("warnings", []),
    }


def git_commit():
    try:
        proc = subprocess.run(
            ["git", "-C", str(REPO), "rev-parse", "--short", "HEAD"], capture_output=True, text=True
        )
        return proc.stdout.strip() if proc.returncode == 0 else "unknown"
    except OSError:
        return "unknown"


# ---------------------------------------------------------------------------------------
# ROSS
# ---------------------------------------------------------------------------------------


@contextlib.contextmanager
def quiet_fds():
    """Silences file descriptors 1 and 2 (CoolProp, loaded by ROSS through `ccp`, prints a
    REFPROP notice from C code at import). Yields a file with what was printed."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = os.dup(1), os.dup(2)
    with tempfile.TemporaryFile(mode="w+") as sink:
        os.dup2(sink.fileno(), 1)
        os.dup2(sink.fileno(), 2)
        try:
            yield sink
        finally:
            sys.stdout.flush()
            sys.stderr.flush()
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            os.close(saved[0])
            os.close(saved[1])


def import_ross(threads):
    """Imports ross, numpy, scipy with `threads` BLAS threads; returns (modules, import
    seconds). The thread count is set through the environment before numpy is loaded."""
    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[var] = str(threads)
    start = time.perf_counter()
    with quiet_fds() as sink:
        try:
            import numpy as np
            import scipy
            import scipy.sparse.linalg as sla
            import ross as rs
        except Exception as e:  # ImportError, or a dependency that fails at import
            sink.seek(0)
            printed = sink.read().strip()
            raise Failure(
                f"cannot import ROSS ({type(e).__name__}: {e}); install it in the Python "
                "that runs this "
                "script: python3.13 -m venv VENV && VENV/bin/pip install ross-rotordynamics"
                + (f"\nIt printed:\n{printed}" if printed else "")
            ) from e
    return (rs, np, scipy, sla), time.perf_counter() - start


def ross_rotor(rs, elements, k_bearing):
    """The tube in ROSS: 1 m Timoshenko elements (shear, rotary inertia, gyroscopic), pinned
    ends as bearings of stiffness k in x and y; kzz = k at node 0 only holds the axial rigid
    motion (ROSS's bearings have no torsional stiffness: the torsional rigid mode stays)."""
    steel = rs.Material(name="tube_steel", rho=RHO, E=YOUNG, Poisson=NU)
    shaft = [
        rs.ShaftElement(
            L=ELEMENT_LENGTH,
            idl=ID,
            odl=OD,
            material=steel,
            shear_effects=True,
            rotary_inertia=True,
            gyroscopic=True,
        )
        for _ in range(elements)
    ]
    bearings = [
        rs.BearingElement(n=0, kxx=k_bearing, kyy=k_bearing, cxx=0.0, kzz=k_bearing),
        rs.BearingElement(n=elements, kxx=k_bearing, kyy=k_bearing, cxx=0.0),
    ]
    return rs.Rotor(shaft, bearing_elements=bearings)


def ross_modal(rotor, count, speed=0.0):
    """run_modal at `speed` (rad/s): [(frequency Hz, mode type)] of the modes it returns."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        modal = rotor.run_modal(speed=speed, num_modes=2 * count)
    freqs = modal.wn / (2.0 * math.pi)
    return [(float(f), modal.shapes[i].mode_type) for i, f in enumerate(freqs)]


def ross_matrices_eigen(mods, rotor, count):
    """ROSS's own M and K at rest, solved without ROSS's filter: the `count` lowest
    eigenvalues of K x = w^2 M x by shift-invert Lanczos at sigma = -1 (rad/s)^2 (K is
    singular: the torsional rigid mode). Returns [(Hz, kind)], kind by the largest share of
    the modal kinetic energy: 'L' lateral (x, y, alpha, beta), 'A' axial (z), 'T' torsion."""
    rs, np, scipy, sla = mods
    m = np.asarray(rotor.M(0))
    k = np.asarray(rotor.K(0))
    vals, vecs = sla.eigsh(k, k=count, M=m, sigma=-1.0, which="LM")
    order = np.argsort(vals)
    out = []
    for j in order:
        x = vecs[:, j]
        share = x * (m @ x)
        lateral = sum(share[d::6].sum() for d in (0, 1, 3, 4))
        axial, torsion = share[2::6].sum(), share[5::6].sum()
        kind = max((lateral, "L"), (axial, "A"), (torsion, "T"))[1]
        out.append((math.sqrt(max(vals[j], 0.0)) / (2.0 * math.pi), kind))
    return out


def run_ross(mods, elements, modes, max_seconds):
    rs, np, scipy, sla = mods
    result = {}
    start = time.perf_counter()
    rotor = ross_rotor(rs, elements, K_BEARING)
    result["build"] = time.perf_counter() - start
    result["ndof"] = int(rotor.ndof)
    result["dof_per_node"] = int(rotor.number_dof)
    result["kappa"] = float(rotor.shaft_elements[0].kappa)

    # Modal analysis at rest. num_modes = 2 * modes: a different cache key (run_modal is
    # memoized) from run_campbell's 2 * (modes + 2), so run_campbell's speed 0 is computed.
    start = time.perf_counter()
    result["rest"] = ross_modal(rotor, modes)
    result["modal_time"] = time.perf_counter() - start
    result["unfiltered"] = ross_matrices_eigen(mods, rotor, 2 * modes + 2)

    speeds = np.array(SPEEDS_RPM) * math.pi / 30.0
    # One speed between grid speeds (not a cache hit, nor cached for run_campbell): the
    # cost of one run_campbell step, to decide whether the whole sweep is affordable.
    probe = 0.5 * (speeds[1] + speeds[2])
    start = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        rotor.run_modal(speed=probe, num_modes=2 * (modes + 2))
    result["one_speed"] = time.perf_counter() - start
    estimate = result["one_speed"] * len(speeds)
    if estimate > max_seconds:
        result["campbell_time"] = estimate
        result["extrapolated"] = True
        result["campbell"] = None
        return result
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        start = time.perf_counter()
        camp = rotor.run_campbell(speeds, frequencies=modes)
        result["campbell_time"] = time.perf_counter() - start
    result["campbell_warnings"] = sorted({str(w.message).strip() for w in caught})
    result["extrapolated"] = False
    wd = np.asarray(camp.wd) / (2.0 * math.pi)  # (speeds, frequencies), Hz
    result["campbell"] = {rpm: sorted(float(f) for f in wd[i]) for i, rpm in enumerate(SPEEDS_RPM)}
    return result


def ross_warm_up(rs):
    """The first run_modal of a process compiles ROSS's numba kernels (mode shapes and
    orbits); done once on a 4-element rotor, timed, so that no timed call includes it."""
    start = time.perf_counter()
    ross_modal(ross_rotor(rs, 4, K_BEARING), 4)
    ross_modal(ross_rotor(rs, 4, K_BEARING), 4, speed=10.0)
    return time.perf_counter() - start


def ross_stiffness_sweep(mods, elements, count):
    """Lowest `count` frequencies of run_modal(speed=0) for each bearing stiffness."""
    rs = mods[0]
    rows = []
    for k in K_SWEEP:
        rotor = ross_rotor(rs, elements, k)
        rows.append((k, [f for f, _ in ross_modal(rotor, count)][:count]))
    return rows


# ---------------------------------------------------------------------------------------
# Report
# ---------------------------------------------------------------------------------------


def rel(a, b):
    return a / b - 1.0


def fmt_rel(x):
    return "—" if x is None else f"{x:+.2e}"


def fmt_f(x):
    return "—" if x is None else f"{x:.7g}"


def flexural(modes):
    return [f for f, kind in modes if kind == "F"]


def lateral(pairs):
    return [f for f, kind in pairs if kind == "Lateral"]


def match_ross(ours_sorted, ross_sorted):
    """ROSS's frequencies aligned with ours: the nearest within 2 % (else None). ROSS drops
    modes below its filter, so a plain index-by-index comparison would shift the pairs."""
    out, pool = [], list(ross_sorted)
    for f in ours_sorted:
        best = min(pool, key=lambda g: abs(g - f), default=None)
        if best is not None and abs(best / f - 1.0) < 0.02:
            out.append(best)
            pool.remove(best)
        else:
            out.append(None)
    return out


def markdown(results, meta, sweeps, axial_torsion):
    lines = []
    w = lines.append
    w("# drillstring against ROSS: results")
    w("")
    w("Written by `bench/ross/compare.py`; do not edit by hand.")
    w("")
    w(f"- drillstring commit `{meta['commit']}`, release build, `--threads {meta['threads']}`")
    w(
        f"- ROSS {meta['ross']}, numpy {meta['numpy']}, scipy {meta['scipy']}, "
        f"Python {meta['python']}, BLAS threads {meta['blas_threads']}"
    )
    w(f"- {meta['machine']}")
    w(
        f"- tube OD {OD} m, ID {ID} m, E {YOUNG:.3g} Pa, rho {RHO:g} kg/m3, nu {NU}; "
        f"1 m elements; pinned-pinned; {len(SPEEDS_RPM)} speeds 0-2000 rpm; "
        f"{meta['modes']} modes (drillstring `modes`, ROSS `frequencies`)"
    )
    w(
        f"- shear factor: drillstring default beta = {BETA_DEFAULT}; ROSS (Cowper) kappa = "
        f"{meta['kappa']:.6f}; the like-for-like runs give drillstring beta = kappa"
    )
    w(f"- ROSS pinned ends: bearings kxx = kyy = {K_BEARING:.0e} N/m"
      + (" (sweep below)" if sweeps else ""))
    w(
        f"- drillstring times: the smallest of {meta['repeat']} runs; ROSS: one run. "
        "The machine is shared with other jobs: repeated runs of this script differ by up "
        "to 50 % in ROSS's times and by a factor 3 in drillstring's milliseconds."
    )
    w("")
    w("## Times")
    w("")
    w(
        "| N | dofs ours (free) | dofs ROSS | ours `modal` wall s | ours `campbell` wall s "
        "| ours campbell stage s | ROSS build s | ROSS run_modal s | ROSS one speed s "
        "| ROSS run_campbell s | ROSS run_campbell / ours `campbell` wall "
        "| ROSS run_campbell / ours campbell stage |"
    )
    w("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for r in results:
        o, s = r["ours_k"], r["ross"]
        stage = o["stages"]["campbell"]
        ct = s["campbell_time"]
        mark = " (extrapolated from one speed)" if s["extrapolated"] else ""
        w(
            f"| {r['N']} | {o['dofs']} | {s['ndof']} | {o['modal_wall']:.3f} | {o['campbell_wall']:.3f} "
            f"| {stage:.4f} | {s['build']:.3f} | {s['modal_time']:.2f} | {s['one_speed']:.2f} "
            f"| {ct:.2f}{mark} | {ct / o['campbell_wall']:.0f} | {ct / stage:.0f} |"
        )
    w("")
    w(
        "ROSS import (once per process, "
        f"{meta['import_time']:.1f} s) and its first run_modal, which compiles the numba "
        f"kernels of the mode shapes ({meta['warm_up']:.1f} s, done once on a 4-element rotor "
        "before anything is timed), are in no column. ROSS run_modal = "
        "`run_modal(speed=0)` of the N-element rotor; ROSS one speed = one `run_modal` as "
        "run_campbell calls it, at a speed between grid speeds. Stages of the drillstring `campbell` "
        "run (summary.json `timings_s`, the smallest of the runs, seconds):"
    )
    w("")
    w("| N | model | static | modal_basis | campbell | outputs |")
    w("|---:|---:|---:|---:|---:|---:|")
    for r in results:
        t = r["ours_k"]["stages"]
        w(
            f"| {r['N']} | {t.get('model', 0):.4f} | {t.get('static', 0):.4f} | "
            f"{t.get('modal_basis', 0):.4f} | {t.get('campbell', 0):.4f} | {t.get('outputs', 0):.4f} |"
        )
    w("")
    for r in results:
        caught = r["ross"].get("campbell_warnings") or []
        if caught:
            w(f"ROSS warnings during run_campbell, N = {r['N']}: " + "; ".join(f"`{c}`" for c in caught))
            w("")
    w("## Six lowest frequencies at rest (Hz)")
    w("")
    w(
        "Bending pairs (x and y copies). TK = Timoshenko closed form with ROSS's kappa, "
        "T0.9 = with beta 0.9, EB = Euler-Bernoulli. ROSS = `run_modal(speed=0)`; "
        "ROSS M,K = ROSS's own matrices solved without its 0.1 rad/s filter."
    )
    w("")
    w(
        "| N | mode | n | EB | TK | ours beta=kappa | ROSS | ROSS M,K | ours/ROSS−1 | ours/TK−1 "
        "| ROSS/TK−1 | T0.9 | ours beta=0.9 | ours(0.9)/T0.9−1 | ours(0.9)/ROSS−1 |"
    )
    w("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for r in results:
        for row in r["rest_rows"]:
            w(
                f"| {r['N']} | {row['mode']} | {row['n']} | {fmt_f(row['eb'])} | {fmt_f(row['tk'])} "
                f"| {fmt_f(row['ours_k'])} | {fmt_f(row['ross']) if row['ross'] else 'dropped'} "
                f"| {fmt_f(row['ross_mk'])} | {fmt_rel(row['d_ours_ross'])} | {fmt_rel(row['d_ours_tk'])} "
                f"| {fmt_rel(row['d_ross_tk'])} | {fmt_f(row['t09'])} | {fmt_f(row['ours_09'])} "
                f"| {fmt_rel(row['d_ours09_t09'])} | {fmt_rel(row['d_ours09_ross'])} |"
            )
    w("")
    verdict = []
    for r in results:
        worst = max(abs(x["d_ours_ross"]) for x in r["rest_rows"] if x["d_ours_ross"] is not None)
        worst09 = max(abs(x["d_ours09_ross"]) for x in r["rest_rows"] if x["d_ours09_ross"] is not None)
        missing = sum(1 for x in r["rest_rows"] if x["ross"] is None)
        verdict.append(
            f"- N = {r['N']}: largest |ours/ROSS − 1| = {worst:.2e} (beta = kappa), "
            f"{worst09:.2e} (beta = 0.9); "
            + ("within 0.5 %" if max(worst, worst09) < TOLERANCE else "NOT within 0.5 %")
            + (f"; {missing} of the six dropped by ROSS's run_modal" if missing else "")
        )
    lines.extend(verdict)
    w("")
    w("## Campbell: the six lowest frequencies at 2000 rpm (Hz)")
    w("")
    w("Sorted by frequency (backward and forward whirl of each pair); ROSS's matched to ours.")
    w("")
    w("| N | # | ours beta=kappa | ROSS | ours/ROSS−1 |")
    w("|---:|---:|---:|---:|---:|")
    for r in results:
        absent = "dropped" if r["ross"]["campbell"] is not None else "not run"
        for i, (f, g) in enumerate(r["top_rows"]):
            w(f"| {r['N']} | {i + 1} | {fmt_f(f)} | {fmt_f(g) if g else absent} | "
              f"{fmt_rel(rel(f, g) if g else None)} |")
    w("")
    if sweeps:
        w("## ROSS bearing stiffness sweep (run_modal at rest, Hz)")
        w("")
        w("The lowest frequency of each of the three lowest pairs ROSS returns, and its relative "
          "difference from the stiffest bearing.")
        w("")
        w("| N | k (N/m) | pair a | pair b | pair c | max rel. diff. from k = "
          f"{K_SWEEP[-1]:.0e} |")
        w("|---:|---:|---:|---:|---:|---:|")
        for n, rows in sweeps:
            ref = rows[-1][1]
            for k, f in rows:
                picks = [f[0], f[2], f[4]]
                refs = [ref[0], ref[2], ref[4]]
                d = max(abs(rel(a, b)) for a, b in zip(picks, refs))
                w(f"| {n} | {k:.0e} | {picks[0]:.9f} | {picks[1]:.9f} | {picks[2]:.9f} | {d:.1e} |")
        w("")
    w("## Axial and torsional modes (N = %d)" % axial_torsion["N"])
    w("")
    w("| | closed form | drillstring | ROSS M,K |")
    w("|---|---:|---:|---:|")
    for label, cf, ours, ross in axial_torsion["rows"]:
        w(f"| {label} | {fmt_f(cf)} | {fmt_f(ours)} | {fmt_f(ross)} |")
    w("")
    w(axial_torsion["note"])
    w("")
    return "\n".join(lines)


def rest_rows(n_elements, ours_k, ours_09, ross, kappa):
    length = n_elements * ELEMENT_LENGTH
    fk = flexural(ours_k["modes"])[:COMPARED]
    f9 = flexural(ours_09["modes"])[:COMPARED]
    if len(fk) < COMPARED or len(f9) < COMPARED:
        raise Failure(f"N = {n_elements}: fewer than {COMPARED} flexural modes in modes.csv; ask more modes")
    ross_lat = match_ross(fk, lateral(ross["rest"]))
    ross_mk = match_ross(fk, [f for f, kind in ross["unfiltered"] if kind == "L"])
    rows = []
    for i in range(COMPARED):
        n = i // 2 + 1
        tk, t09 = timoshenko_hz(n, length, kappa), timoshenko_hz(n, length, BETA_DEFAULT)
        g = ross_lat[i]
        rows.append({
            "mode": i + 1,
            "n": n,
            "eb": euler_bernoulli_hz(n, length),
            "tk": tk,
            "t09": t09,
            "ours_k": fk[i],
            "ours_09": f9[i],
            "ross": g,
            "ross_mk": ross_mk[i],
            "d_ours_ross": rel(fk[i], g) if g else None,
            "d_ours_tk": rel(fk[i], tk),
            "d_ross_tk": rel(g, tk) if g else None,
            "d_ours09_t09": rel(f9[i], t09),
            "d_ours09_ross": rel(f9[i], g) if g else None,
        })
    return rows


def axial_torsion_check(binary, work, mods, n_elements, kappa):
    """drillstring with enough modes to reach the first torsional and axial modes, against
    ROSS's matrices (which have them too: 6 dof per node) and the closed forms."""
    length = n_elements * ELEMENT_LENGTH
    # Bending pairs below the first axial frequency, plus a few.
    f_ax = axial_fixed_free_hz(1, length)
    pairs = int(math.sqrt(f_ax / euler_bernoulli_hz(1, length))) + 1
    modes = 2 * pairs + 4
    name = f"tube_{n_elements}_axial_torsion"
    case = work / f"{name}.toml"
    case.write_text(case_toml(name, n_elements, kappa, modes))
    out = work / f"{name}_modal"
    run_process([binary, "modal", case, "-o", out, "--no-plots"])
    ours = read_modes(out / "modes.csv")
    ours_t = [f for f, k in ours if k == "T"]
    ours_l = [f for f, k in ours if k == "L"]
    rotor = ross_rotor(mods[0], n_elements, K_BEARING)
    ross = ross_matrices_eigen(mods, rotor, modes + 8)
    ross_t = [f for f, k in ross if k == "T" and f > 1e-3]  # skip the rigid torsion mode
    ross_a = [f for f, k in ross if k == "A"]
    ross_rigid = [f for f, k in ross if k == "T" and f <= 1e-3]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        types = [t for _, t in ross_modal(rotor, modes + 8)]
    first = lambda xs: xs[0] if xs else None
    rows = [
        ("first torsional, fixed-free (drillstring: rz held at the top)",
         torsion_fixed_free_hz(1, length), first(ours_t), None),
        ("first torsional, free-free (ROSS: no torsional restraint)",
         torsion_free_free_hz(1, length), None, first(ross_t)),
        ("first axial, fixed-free (w / kzz held at the top)",
         axial_fixed_free_hz(1, length), first(ours_l), first(ross_a)),
    ]
    note = (
        f"drillstring asked for {modes} modes: {len(ours_t)} torsional and {len(ours_l)} axial among "
        f"them. ROSS's matrices also have a rigid torsional mode at {first(ross_rigid) or 0:.1e} Hz "
        f"(its bearings have no torsional stiffness); `run_modal` drops it with its 0.1 rad/s filter "
        f"and labels its modes {sorted(set(types))} (mode_type)."
    )
    return {"N": n_elements, "rows": rows, "note": note}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--elements", type=int, nargs="+", default=[50, 100, 200],
                    help="numbers of 1 m elements (default 50 100 200)")
    ap.add_argument("--modes", type=int, default=12,
                    help="modes kept by both programs (drillstring `modes`, ROSS `frequencies`)")
    ap.add_argument("--repeat", type=int, default=10, help="drillstring runs per case (best kept)")
    ap.add_argument("--binary", default=None, help="drillstring binary (default target/release/drillstring)")
    ap.add_argument("--work", default=str(HERE / "out"), help="directory for the cases and outputs")
    ap.add_argument("--results", default=str(HERE / "results.md"), help="Markdown results file")
    ap.add_argument("--ross-max-seconds", type=float, default=600.0,
                    help="above this estimate, ROSS's run_campbell is extrapolated from one speed")
    ap.add_argument("--threads", type=int, default=1,
                    help="threads of both programs: drillstring --threads, ROSS's BLAS (default 1)")
    ap.add_argument("--no-sweep", action="store_true", help="skip the ROSS bearing stiffness sweep")
    args = ap.parse_args()
    if args.modes < COMPARED:
        raise Failure(f"--modes must be at least {COMPARED}")
    if args.threads < 1:
        raise Failure("--threads must be at least 1")
    if args.repeat < 1:
        raise Failure("--repeat must be at least 1")

    binary = find_binary(args.binary)
    work = Path(args.work)
    work.mkdir(parents=True, exist_ok=True)
    mods, import_time = import_ross(args.threads)
    rs, np, scipy, sla = mods
    warm_up = ross_warm_up(rs)
    kappa = cowper_kappa(ID / OD, NU)
    print(f"drillstring {binary} (commit {git_commit()}); ROSS {rs.__version__}, numpy "
          f"{np.__version__}, scipy {scipy.__version__}; import ross {import_time:.1f} s")
    print(f"Cowper kappa (ID/OD = {ID / OD:.5f}, nu = {NU}) = {kappa:.6f}")

    results = []
    for n in args.elements:
        print(f"\nN = {n}: drillstring ...", flush=True)
        ours_09 = run_drillstring(binary, work, n, BETA_DEFAULT, args.modes, args.repeat, "beta0.9",
                                  args.threads)
        ours_k = run_drillstring(binary, work, n, round(kappa, 9), args.modes, args.repeat, "kappa",
                                 args.threads)
        print(f"  campbell wall {ours_k['campbell_wall']:.3f} s (stage {ours_k['stages']['campbell']:.4f} s),"
              f" modal wall {ours_k['modal_wall']:.3f} s, {ours_k['dofs']} free dofs", flush=True)
        print(f"N = {n}: ROSS ...", flush=True)
        ross = run_ross(mods, n, args.modes, args.ross_max_seconds)
        if abs(ross["kappa"] / kappa - 1.0) > 1e-9:
            raise Failure(f"ROSS's kappa {ross['kappa']} is not Cowper's {kappa}: check its formula")
        print(f"  {ross['dof_per_node']} dof per node, {ross['ndof']} dofs; build {ross['build']:.3f} s,"
              f" run_modal {ross['modal_time']:.2f} s, one speed {ross['one_speed']:.2f} s, run_campbell "
              f"{ross['campbell_time']:.2f} s{' (extrapolated)' if ross['extrapolated'] else ''}", flush=True)
        rows = rest_rows(n, ours_k, ours_09, ross, kappa)
        for row in rows:
            print(f"  mode {row['mode']}: ours {row['ours_k']:.9f}  ROSS {fmt_f(row['ross'])}  "
                  f"TK {row['tk']:.9f}  ours/ROSS-1 {fmt_rel(row['d_ours_ross'])}")
        top = max(SPEEDS_RPM)
        ours_top = [f for f, k in ours_k["campbell"][top] if k == "F"][:COMPARED]
        ross_top = match_ross(ours_top, ross["campbell"][top]) if ross["campbell"] else [None] * len(ours_top)
        results.append({"N": n, "ours_k": ours_k, "ours_09": ours_09, "ross": ross,
                        "rest_rows": rows, "top_rows": list(zip(ours_top, ross_top))})

    sweeps = []
    if not args.no_sweep:
        for n in args.elements:
            print(f"\nbearing stiffness sweep, N = {n} ...", flush=True)
            sweeps.append((n, ross_stiffness_sweep(mods, n, COMPARED)))
    print("\naxial and torsional modes ...", flush=True)
    at = axial_torsion_check(binary, work, mods, min(args.elements), kappa)

    try:
        blas = {i.get("num_threads") for i in __import__("threadpoolctl").threadpool_info()}
        blas_threads = ", ".join(str(b) for b in sorted(blas)) or "unknown"
    except ImportError:
        blas_threads = "unknown"
    meta = {
        "commit": git_commit(),
        "cpus": os.cpu_count(),
        "ross": rs.__version__,
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "python": platform.python_version(),
        "blas_threads": blas_threads,
        "machine": f"{platform.machine()}, {os.cpu_count()} cores, {platform.system()} {platform.release()}",
        "modes": args.modes,
        "kappa": kappa,
        "repeat": args.repeat,
        "threads": args.threads,
        "import_time": import_time,
        "warm_up": warm_up,
    }
    text = markdown(results, meta, sweeps, at)
    Path(args.results).write_text(text)
    print("\n" + text)
    print(f"written {args.results}")
    failed = [r["N"] for r in results
              if any(d is not None and abs(d) >= TOLERANCE
                     for x in r["rest_rows"] for d in (x["d_ours_ross"], x["d_ours09_ross"]))]
    if failed:
        print(f"compare.py: frequencies differ by 0.5 % or more for N = {failed}", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except Failure as e:
        print(f"compare.py: {e}", file=sys.stderr)
        sys.exit(1)
