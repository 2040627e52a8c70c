#!/usr/bin/env python3
"""The numbers of docs/paper-reproduction.md, computed from the program's CSV/JSON outputs.

Run from the repository root (it builds the release binary first):

    python3 scripts/reproduction_numbers.py

For each paper well it runs, into out/reproduction/numbers/WELL/ (gitignored):

- `campbell --no-plots` with the case as shipped (10 modes, friction on): statics with
  friction, Campbell diagram;
- `campbell --no-plots --modes 50`: the same with the first T and L modes of the S well;
- `static --no-plots` on a copy of the case with `[static] friction = false`;
- `campbell --no-plots` on a copy with a 1 rpm speed grid (grid sensitivity of the
  instability ranges and of the F/T mixing).

and replaces the block between `<!-- numbers:begin -->` and `<!-- numbers:end -->` of
docs/paper-reproduction.md with Markdown tables (also written to
out/reproduction/numbers.md). Standard library only (csv, json, tomllib).

The "1-dof" columns are the closed forms of a rigid pipe section in the rotating fluid of
Eq. 12 (MODEL.md §3), per unit length: steel plus inner fluid mass M = rho S + rho_f pi Ri^2,
added mass m_a; for a whirl z = u + i v the equation is
(M + m_a) z'' - i m_a Omega z' + (k - m_a Omega^2 / 4) z = 0, so with w0^2 = k / (M + m_a):
  - the two roots coalesce (flutter onset) at Omega = 2 w0 (M + m_a) / sqrt(M m_a), at the
    whirl frequency m_a / (M + m_a) * Omega / 2;
  - a mode with one stiff and one soft direction (a pipe lying on the wall: radial contact
    stiffness, soft tangential) softens as w^2 = w0^2 - m_a / (M + m_a) * Omega^2 / 4 and
    diverges (real root, f = 0) at Omega = 2 w0 sqrt((M + m_a) / m_a).
"""

import csv
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tomllib
from collections import defaultdict

from docblock import replace_block

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir))
BIN = os.path.join(ROOT, "target", "release", "drillstring")
OUT = os.path.join(ROOT, "out", "reproduction", "numbers")
DOC = os.path.join(ROOT, "docs", "paper-reproduction.md")
BEGIN, END = "<!-- numbers:begin -->", "<!-- numbers:end -->"

# Trajectory zones of the reconstructed wells (MODEL.md §11), MD in m.
ZONES = {
    "paper_s_well": [("vertical", 0, 300), ("build 3°/30 m", 300, 600), ("hold 30°", 600, 1100),
                     ("drop 2°/30 m", 1100, 1550), ("vertical", 1550, 2000)],
    "paper_3d_well": [("vertical", 0, 200), ("build + turn", 200, 800), ("hold 60°", 800, 2000)],
}
LABEL = {"paper_s_well": "S well", "paper_3d_well": "3D well"}
SECTION_MD = 113.0


# ---------------------------------------------------------------- running the program

def sh(args):
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL)


def variant(case, name, edit):
    """A copy of the case (and its survey) in OUT/case/name.toml with `edit` applied."""
    src = os.path.join(ROOT, "cases", case + ".toml")
    text = open(src).read()
    new = edit(text)
    if new == text:
        sys.exit(f"{src}: the edit for {name} changed nothing")
    d = os.path.join(OUT, case)
    os.makedirs(d, exist_ok=True)
    survey = re.search(r'^survey\s*=\s*"([^"]+)"', text, re.M)
    if survey:
        shutil.copy(os.path.join(ROOT, "cases", survey.group(1)), d)
    path = os.path.join(d, name + ".toml")
    with open(path, "w") as f:
        f.write(new)
    return path


def runs(case):
    d = os.path.join(OUT, case)
    c = os.path.join(ROOT, "cases", case + ".toml")
    sh([BIN, "campbell", c, "-o", os.path.join(d, "c10"), "--no-plots"])
    sh([BIN, "campbell", c, "-o", os.path.join(d, "c50"), "--no-plots", "--modes", "50"])
    nofric = variant(case, "no_friction",
                     lambda t: re.sub(r"^friction = true", "friction = false", t, flags=re.M))
    sh([BIN, "static", nofric, "-o", os.path.join(d, "static_no_friction"), "--no-plots"])
    fine = variant(case, "fine_grid", lambda t: re.sub(
        r"^speeds_rpm = .*$", "speeds_rpm = { from = 0.0, to = 600.0, step = 1.0 }", t, flags=re.M))
    sh([BIN, "campbell", fine, "-o", os.path.join(d, "fine"), "--no-plots"])
    # The same without the outer-fluid friction (f_f = 0: no gamma terms in C_fe, K_fe).
    ff0 = variant(case, "fine_grid_ff0", lambda t: re.sub(
        r"^friction_factor = .*$", "friction_factor = 0.0", re.sub(
            r"^speeds_rpm = .*$", "speeds_rpm = { from = 0.0, to = 600.0, step = 1.0 }", t, flags=re.M),
        flags=re.M))
    sh([BIN, "campbell", ff0, "-o", os.path.join(d, "fine_ff0"), "--no-plots"])
    return d


# ---------------------------------------------------------------- reading the outputs

def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def fl(r, k):
    return float(r[k])


def load_campbell(d):
    tracks = defaultdict(dict)
    for r in read_csv(os.path.join(d, "campbell.csv")):
        tracks[int(r["track"])][fl(r, "speed_rpm")] = r
    return {
        "tracks": tracks,
        "summary": json.load(open(os.path.join(d, "summary.json"))),
        "instab": read_csv(os.path.join(d, "instability.csv")),
        "critical": read_csv(os.path.join(d, "critical_speeds.csv")),
        "modes": read_csv(os.path.join(d, "modes.csv")),
    }


# ---------------------------------------------------------------- section masses

def masses(case):
    """Lateral mass per metre M (steel + inner fluid) and added mass m_a of the drill pipe
    (joint average, tool joints included) in each well section, and of the collars in the
    last section."""
    c = tomllib.load(open(os.path.join(ROOT, "cases", case + ".toml"), "rb"))
    rho_f = c["fluid"]["density"]
    mats = c["materials"]

    def m_of(od, idi, mat):
        rho = mats[mat]["density"]
        return rho * math.pi / 4 * (od ** 2 - idi ** 2) + rho_f * math.pi / 4 * idi ** 2

    def ma_of(od, hole):
        ri, re_ = od / 2, hole / 2
        return rho_f * math.pi * ri ** 2 * (ri ** 2 + re_ ** 2) / (re_ ** 2 - ri ** 2)

    pipe = next(s for s in c["string"] if s["type"] == "drill_pipe")
    collar = next(s for s in c["string"] if s["type"] == "collar")
    tj = pipe["tool_joint"]
    body = pipe["length"] - 2 * tj["length"]
    mat_p = pipe.get("material", "steel")
    out = {}
    for sec in c["well"]["sections"]:
        h = sec["diameter"]
        m = (body * m_of(pipe["od"], pipe["id"], mat_p) + 2 * tj["length"] * m_of(tj["od"], tj["id"], mat_p)) / pipe["length"]
        ma = (body * ma_of(pipe["od"], h) + 2 * tj["length"] * ma_of(tj["od"], h)) / pipe["length"]
        out[f"drill pipe in {sec['name']}"] = (m, ma)
    last = c["well"]["sections"][-1]
    out[f"collars in {last['name']}"] = (m_of(collar["od"], collar["id"], collar.get("material", "steel")),
                                         ma_of(collar["od"], last["diameter"]))
    return out


def flutter_ratio(m, ma):
    return 2 * (m + ma) / math.sqrt(m * ma)


def kappa(m, ma):
    return ma / (m + ma)


# ---------------------------------------------------------------- formatting

def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(x) for x in r) + " |" for r in rows]
    return "\n".join(out)


def f1(x):
    return f"{x:.1f}"


def pct(x):
    return f"{100 * x:.1f} %"


# ---------------------------------------------------------------- statics

def statics(case, d):
    mesh = read_csv(os.path.join(d, "c10", "mesh_nodes.csv"))
    on = read_csv(os.path.join(d, "c10", "static_nodes.csv"))
    off = read_csv(os.path.join(d, "static_no_friction", "static_nodes.csv"))
    e_on = read_csv(os.path.join(d, "c10", "static_elements.csv"))
    e_off = read_csv(os.path.join(d, "static_no_friction", "static_elements.csv"))
    s_on = json.load(open(os.path.join(d, "c10", "summary.json")))
    s_off = json.load(open(os.path.join(d, "static_no_friction", "summary.json")))
    c = tomllib.load(open(os.path.join(ROOT, "cases", case + ".toml"), "rb"))
    tob, wob = c["loads"]["tob"], c["loads"]["wob"]
    tvd = [fl(n, "tvd") for n in mesh]

    res = {}
    res["iterations"] = (s_on["static_iterations"], s_off["static_iterations"])
    res["hook"] = (s_on["hook_load"], s_off["hook_load"])
    res["torque"] = (s_on["surface_torque"], s_off["surface_torque"])
    res["contacts"] = (s_on["contact_nodes"], s_off["contact_nodes"])
    res["sum_ft"] = sum(abs(fl(n, "friction_torque")) for n in on)
    res["tob"], res["wob"] = tob, wob

    k = max(range(len(on)), key=lambda i: fl(on[i], "normal_force"))
    res["nmax"] = (fl(on[k], "normal_force"), fl(on[k], "md"), tvd[k], mesh[k]["section"],
                   fl(mesh[k], "inclination_deg"), fl(mesh[k], "dls_deg_per_30m"))
    koff = max(range(len(off)), key=lambda i: fl(off[i], "normal_force"))
    res["nmax_off"] = (fl(off[koff], "normal_force"), fl(off[koff], "md"), tvd[koff])
    peaks = []
    for i in sorted(range(len(on)), key=lambda i: -fl(on[i], "normal_force")):
        if on[i]["in_contact"] != "1" or len(peaks) == 4:
            continue
        if all(abs(fl(on[i], "md") - fl(on[j], "md")) > 100 for j in peaks):
            peaks.append(i)
    res["peaks"] = [(fl(on[i], "normal_force"), fl(on[i], "md"), tvd[i]) for i in sorted(peaks, key=lambda i: fl(on[i], "md"))]
    res["fmax"] = max(fl(n, "friction_force") for n in on)
    res["tmax"] = max(abs(fl(n, "friction_torque")) for n in on)
    total = sum(fl(n, "normal_force") for n in on)

    zones = []
    for name, a, b in ZONES[case]:
        idx = [i for i, n in enumerate(on) if a <= fl(n, "md") < b or (b == 2000 and fl(n, "md") == b)]
        cont = [i for i in idx if on[i]["in_contact"] == "1"]
        if cont:
            j = max(cont, key=lambda i: fl(on[i], "normal_force"))
            nsum = sum(fl(on[i], "normal_force") for i in idx)
            zones.append([f"{name}, MD {a}–{b}", f"{min(tvd[i] for i in idx):.0f}–{max(tvd[i] for i in idx):.0f}",
                          len(cont), f"{fl(on[j], 'normal_force'):.0f} N at MD {fl(on[j], 'md'):.1f} (TVD {tvd[j]:.0f})",
                          f"{nsum / len(cont):.0f} N", pct(nsum / total)])
        else:
            zones.append([f"{name}, MD {a}–{b}", f"{min(tvd[i] for i in idx):.0f}–{max(tvd[i] for i in idx):.0f}",
                          0, "—", "—", "0 %"])
    res["zones"] = zones
    band = sum(fl(n, "normal_force") for n, t in zip(on, tvd) if 400 <= t <= 1200)
    res["share_400_1200"] = band / total
    res["share_curved"] = sum(fl(n, "normal_force") for n, m in zip(on, mesh)
                              if fl(m, "dls_deg_per_30m") > 1e-6) / total
    first = next(i for i, n in enumerate(on) if n["in_contact"] == "1")
    res["first_contact"] = (fl(on[first], "md"), tvd[first], fl(on[first], "normal_force"))

    res["w_bit"] = max(fl(n, "w") for n in on)
    res["w_bit_off"] = max(fl(n, "w") for n in off)

    j = min(range(len(on)), key=lambda i: abs(fl(on[i], "md") - SECTION_MD))

    def sect(n):
        u, v = fl(n, "u"), fl(n, "v")
        return (fl(n, "md"), u * 1e3, v * 1e3, math.hypot(u, v) * 1e3, math.degrees(math.atan2(v, u)),
                fl(n, "gap") * 1e3, n["in_contact"] == "1")
    res["section"] = (sect(on[j]), sect(off[j]))
    # Contact direction change at the contact nodes (friction on vs off, both in contact).
    dang = []
    for a, b in zip(on, off):
        if a["in_contact"] == "1" and b["in_contact"] == "1":
            x = math.degrees(math.atan2(fl(a, "v"), fl(a, "u")) - math.atan2(fl(b, "v"), fl(b, "u")))
            dang.append(abs((x + 180) % 360 - 180))
    dang.sort()
    res["dangle"] = (len(dang), dang[len(dang) // 2] if dang else float("nan"), max(dang) if dang else float("nan"))

    res["dF_max"] = max(abs(fl(a, "axial_force") - fl(b, "axial_force")) for a, b in zip(e_on, e_off))
    res["F_max"] = max(abs(fl(a, "axial_force")) for a in e_on)
    res["bit_element"] = (fl(e_on[-1], "axial_force"), fl(e_on[-1], "torque"),
                          fl(e_off[-1], "axial_force"), fl(e_off[-1], "torque"))
    res["T_off_dev"] = max(abs(fl(e, "torque") + tob) for e in e_off)
    # Torque jumps between adjacent elements against the friction torque of the node between.
    jumps = [(abs(fl(e_on[i], "torque") - fl(e_on[i - 1], "torque")), abs(fl(on[i], "friction_torque")))
             for i in range(1, len(e_on))]
    res["jumps"] = (sum(1 for a, _ in jumps if a > 0.01), sum(1 for _, b in jumps if b > 0.01),
                    max(abs(a - b) for a, b in jumps), max(a for a, _ in jumps))
    return res


def statics_tables(S):
    a, b = S["paper_s_well"], S["paper_3d_well"]
    rows = []

    def both(name, fn):
        rows.append([name, fn(a), fn(b)])

    both("Newton iterations (friction on / off)", lambda r: f"{r['iterations'][0]} / {r['iterations'][1]}")
    both("nodes in contact (friction on / off)", lambda r: f"{r['contacts'][0]} / {r['contacts'][1]}")
    both("hook load, friction on / off", lambda r: f"{r['hook'][0] / 1e3:.1f} / {r['hook'][1] / 1e3:.1f} kN")
    both("surface torque, friction on / off (TOB 4.905 kN·m)",
         lambda r: f"{r['torque'][0] / 1e3:.3f} / {r['torque'][1] / 1e3:.3f} kN·m")
    both("surface torque − TOB against Σ friction torques (friction on)",
         lambda r: f"{(r['torque'][0] - r['tob']) / 1e3:.3f} vs {r['sum_ft'] / 1e3:.3f} kN·m")
    both("largest normal contact force (friction on)",
         lambda r: "{:.0f} N at MD {:.1f} m, TVD {:.0f} m ({}, inc {:.1f}°, DLS {:.2f}°/30 m)".format(*r["nmax"]))
    both("largest normal contact force (friction off)",
         lambda r: "{:.0f} N at MD {:.1f} m, TVD {:.0f} m".format(*r["nmax_off"]))
    both("the 4 largest contact-force peaks at least 100 m apart (friction on)",
         lambda r: "; ".join(f"{n:.0f} N at MD {md:.0f} (TVD {t:.0f})" for n, md, t in r["peaks"]))
    both("largest friction force / friction torque at a node",
         lambda r: f"{r['fmax']:.0f} N / {r['tmax']:.1f} N·m")
    both("first contact node from the surface", lambda r: "MD {:.1f} m, TVD {:.0f} m, {:.0f} N".format(*r["first_contact"]))
    both("share of Σ normal force at nodes with DLS > 0 (curved zones)", lambda r: pct(r["share_curved"]))
    both("share of Σ normal force at TVD 400–1200 m", lambda r: pct(r["share_400_1200"]))
    both("axial displacement w at the bit (friction on / off)",
         lambda r: f"{r['w_bit']:.3f} / {r['w_bit_off']:.3f} m")

    def sec(r):
        (md, u, v, rr, ang, gap, c), (_, u2, v2, rr2, ang2, gap2, c2) = r["section"]
        return (f"MD {md:.1f} m: with friction u = {u:.2f}, v = {v:.2f} mm, r = {rr:.2f} mm at {ang:.1f}°, "
                f"gap {gap:.1f} mm{' (contact)' if c else ' (no contact)'}; without: u = {u2:.2f}, v = {v2:.2f} mm, "
                f"at {ang2:.1f}°, gap {gap2:.1f} mm{' (contact)' if c2 else ' (no contact)'}")
    both("cross-section near s = 113 m", sec)
    both("contact direction, friction on vs off, nodes in contact in both: median / max change "
         "(atan 0.2 = 11.3°, atan 0.3 = 16.7°)",
         lambda r: f"{r['dangle'][1]:.1f}° / {r['dangle'][2]:.1f}° ({r['dangle'][0]} nodes)")
    both("max \\|ΔF0\\| between friction on and off (largest \\|F0\\|)",
         lambda r: f"{r['dF_max']:.1f} N ({r['dF_max'] / r['F_max'] * 100:.3f} % of {r['F_max'] / 1e3:.1f} kN)")
    both("bit element F0, T0 (friction on; off)",
         lambda r: "{:.0f} N, {:.1f} N·m; {:.0f} N, {:.1f} N·m".format(*r["bit_element"]))
    both("friction off: max \\|T0 + TOB\\| over the elements", lambda r: f"{r['T_off_dev']:.2e} N·m")
    both("torque jumps > 0.01 N·m between adjacent elements / nodes with friction torque > 0.01 N·m",
         lambda r: f"{r['jumps'][0]} / {r['jumps'][1]}")
    both("max \\| \\|jump\\| − \\|node friction torque\\| \\| (largest jump)",
         lambda r: f"{r['jumps'][2]:.2e} N·m ({r['jumps'][3]:.1f} N·m)")
    out = [table(["static result", "S well", "3D well"], rows)]
    for case in ("paper_s_well", "paper_3d_well"):
        out.append(f"Contact forces by trajectory zone, {LABEL[case]} (friction on):\n\n" + table(
            ["zone (m)", "TVD (m)", "contact nodes", "largest normal force", "mean at contact nodes",
             "share of Σ normal force"], S[case]["zones"]))
    return "\n\n".join(out)


# ---------------------------------------------------------------- Campbell

def f_of(rows, rpm):
    return fl(rows[rpm], "frequency_hz")


def interp_f(rows, rpm):
    sp = sorted(rows)
    for a, b in zip(sp, sp[1:]):
        if a <= rpm <= b:
            fa, fb = f_of(rows, a), f_of(rows, b)
            return fa + (fb - fa) * (rpm - a) / (b - a)
    return f_of(rows, sp[-1])


def flat_spread(C, kind):
    out = []
    for t, rows in C["tracks"].items():
        if all(r["kind"] == kind for r in rows.values()):
            f = [f_of(rows, s) for s in rows]
            out.append((f_of(rows, 0.0), (max(f) - min(f)) / f_of(rows, 0.0), t))
    return sorted(out)


def campbell_numbers(case, d):
    C10 = load_campbell(os.path.join(d, "c10"))
    C50 = load_campbell(os.path.join(d, "c50"))
    CF = load_campbell(os.path.join(d, "fine"))
    CF0 = load_campbell(os.path.join(d, "fine_ff0"))
    M = masses(case)
    r = {"C10": C10, "C50": C50, "CF": CF, "CF0": CF0, "M": M}
    return r


def campbell_tables(R):
    rows = []

    def both(name, fn):
        rows.append([name, fn("paper_s_well"), fn("paper_3d_well")])

    def basis(c):
        fs = R[c]["C10"]["summary"]["basis_frequencies_hz"]
        kinds = [m["kind"] for m in R[c]["C10"]["modes"]]
        return f"{min(fs):.4f}–{max(fs):.4f} Hz; " + ", ".join(f"{kinds.count(k)} {k}" for k in "FTL")
    both("10-mode basis at rest (the paper's size)", basis)

    def basis50(c):
        fs = R[c]["C50"]["summary"]["basis_frequencies_hz"]
        kinds = [m["kind"] for m in R[c]["C50"]["modes"]]
        return f"{min(fs):.4f}–{max(fs):.4f} Hz; " + ", ".join(f"{kinds.count(k)} {k}" for k in "FTL")
    both("50-mode basis at rest", basis50)

    def lt(c, N):
        C = R[c][N]
        parts = []
        for kind in "TL":
            for f0, s, _ in flat_spread(C, kind):
                parts.append(f"{kind} {f0:.4f} Hz: {100 * s:.2f} %")
        return "; ".join(parts) if parts else "no T or L track in the basis"
    both("L and T tracks: (max − min) / f(0) over 0–600 rpm, 10 modes", lambda c: lt(c, "C10"))
    both("same, 50 modes", lambda c: lt(c, "C50"))

    def fsplit(c, N="CF"):
        # The lowest pair on the 1 rpm grid: largest split before the two curves meet, the
        # speed where they meet (relative gap < 5 %), the gap left at 600 rpm.
        C = R[c][N]
        (ta, ra), (tb, rb) = sorted(C["tracks"].items(), key=lambda kv: f_of(kv[1], 0.0))[:2]
        sp = sorted(ra)
        gap = {s: abs(f_of(ra, s) - f_of(rb, s)) / max(f_of(ra, s), f_of(rb, s), 1e-12) for s in sp}
        meet = next((s for s in sp if s > 0 and all(gap[q] < 0.05 for q in sp if q >= s)), None)
        before = [s for s in sp if 0 < s < (meet if meet is not None else 601)]
        sm = max(before, key=lambda s: gap[s]) if before else 0.0
        lo, hi = sorted((f_of(ra, sm), f_of(rb, sm)))
        s = (f"pair {f_of(ra, 0.0):.4f} / {f_of(rb, 0.0):.4f} Hz at rest; widest split at {sm:.0f} rpm: "
             f"{lo:.4f} / {hi:.4f} Hz")
        if meet is not None:
            s += f"; within 5 % of each other from {meet:.0f} rpm"
        s += f"; relative gap at 600 rpm {100 * gap[600.0]:.1f} % ({f_of(ra, 600.0):.3f} / {f_of(rb, 600.0):.3f} Hz)"
        return s
    both("lowest F pair: split at low speed, merging (10 modes, 1 rpm grid)", fsplit)
    both("same without outer-fluid friction (f_f = 0)", lambda c: fsplit(c, "CF0"))

    def high(c):
        C = R[c]["C10"]
        unstable = {int(x["track"]) for x in C["instab"] if float(x["to_rpm"]) >= 600}
        fu = [f_of(rows, 600.0) for t, rows in C["tracks"].items() if t in unstable]
        fs = [f_of(rows, 600.0) for t, rows in C["tracks"].items()
              if t not in unstable and rows[600.0]["kind"] == "F"]
        s = f"unstable F tracks {min(fu):.3f}–{max(fu):.3f} Hz" if fu else "no unstable F track"
        if fs:
            s += f", stable F tracks {min(fs):.3f}–{max(fs):.3f} Hz"
        allf = fu + fs
        s += f"; f / (rpm/60) = {min(allf) / 10:.3f}–{max(allf) / 10:.3f}"
        return s
    both("F tracks at 600 rpm (10 modes)", high)

    def slope_theory(c):
        return "; ".join(f"{k}: {kappa(*v) / 2:.3f}" for k, v in R[c]["M"].items())
    both("1-dof high-speed slope m_a / (2 (M + m_a)) of f against rpm/60", slope_theory)

    def onset(c, N):
        s = R[c][N]["summary"]
        v = s["instability_onset_rpm"]
        return f"{v:.1f} rpm, {s['unstable_ranges']} unstable ranges" if v is not None else "none"
    both("instability onset, 10 modes, 10 rpm grid (paper: ≈ 250 S, ≈ 200 3D)", lambda c: onset(c, "C10"))
    both("same, 1 rpm grid", lambda c: onset(c, "CF"))
    both("same, 50 modes", lambda c: onset(c, "C50"))
    both("same, 1 rpm grid, without outer-fluid friction (f_f = 0)", lambda c: onset(c, "CF0"))

    def lowest(c, N):
        C = R[c][N]
        first = min(C["instab"], key=lambda x: float(x["from_rpm"]))
        t = int(first["track"])
        return (f"track {t} (f at rest {f_of(C['tracks'][t], 0.0):.4f} Hz) from {float(first['from_rpm']):.1f} "
                f"to {float(first['to_rpm']):.1f} rpm")
    both("first unstable range, 1 rpm grid", lambda c: lowest(c, "CF"))
    both("first unstable range, 1 rpm grid, f_f = 0", lambda c: lowest(c, "CF0"))

    def crit(c):
        cs = R[c]["C10"]["critical"]
        sp = [float(x["speed_rpm"]) for x in cs]
        return f"{len(sp)}, from {min(sp):.1f} to {max(sp):.1f} rpm" if sp else "none"
    both("critical speeds f = rpm/60 (10 modes)", crit)

    def coupling(c, N, kind_a, key):
        C = R[c][N]
        best = None
        for t, rows in C["tracks"].items():
            for s, row in rows.items():
                if row["kind"] == kind_a:
                    v = fl(row, key)
                    if best is None or v > best[0]:
                        best = (v, t, s, f_of(rows, s))
        if best is None:
            return "—"
        return f"{best[0] / 2 * 100:.1f} % (track {best[1]}, {best[2]:.0f} rpm, {best[3]:.4f} Hz)"
    both("largest torsional energy share N_T/2 of an F mode, 10 modes (10 rpm grid)",
         lambda c: coupling(c, "C10", "F", "n_t"))
    both("same, 1 rpm grid", lambda c: coupling(c, "CF", "F", "n_t"))
    both("largest flexural share N_F/2 of a T mode, 10 modes", lambda c: coupling(c, "C10", "T", "n_f"))
    both("same, 50 modes", lambda c: coupling(c, "C50", "T", "n_f"))

    def tshare(c, N):
        C = R[c][N]
        parts = []
        for t, rows in C["tracks"].items():
            if rows[0.0]["kind"] == "T":
                nf = [fl(x, "n_f") / 2 * 100 for x in rows.values()]
                parts.append(f"T {f_of(rows, 0.0):.4f} Hz: N_F/2 = {min(nf):.1f}–{max(nf):.1f} %")
        return "; ".join(parts) or "—"
    both("T tracks: flexural share over 0–600 rpm, 50 modes", lambda c: tshare(c, "C50"))
    out = [table(["Campbell result", "S well", "3D well"], rows)]

    # Instability mechanism: the first unstable ranges against the 1-dof flutter onset.
    for c in ("paper_s_well", "paper_3d_well"):
        C = R[c]["CF"]
        rows = []
        for x in sorted(C["instab"], key=lambda x: float(x["from_rpm"]))[:6]:
            t = int(x["track"])
            tr = C["tracks"][t]
            f0, on = f_of(tr, 0.0), float(x["from_rpm"])
            fo = interp_f(tr, on)
            kind = "f → 0 (real root)" if fo / (on / 120) < 0.05 else "two roots meet (flutter)"
            rows.append([t, f"{f0:.4f}", f"{on:.1f}–{float(x['to_rpm']):.1f}", f"{on / 60 / f0:.2f}",
                         f"{fo:.4f}", f"{fo / (on / 120):.2f}", kind])
        theory = "; ".join(f"{k}: {flutter_ratio(*v):.2f} (whirl at {kappa(*v):.2f} · Ω/2; f → 0 at {2 / math.sqrt(kappa(*v)):.2f})"
                           for k, v in R[c]["M"].items())
        out.append(f"First unstable ranges, {LABEL[c]}, 10 modes, 1 rpm grid. 1-dof flutter onset (rpm/60)/f0 = "
                   f"2 (M + m_a)/√(M m_a): {theory}.\n\n" + table(
                       ["track", "f at rest (Hz)", "unstable range (rpm)", "(onset rpm/60) / f0",
                        "f at onset (Hz)", "f at onset / (Ω/2)", "at the onset"], rows))

    # Divergence (real roots) of the 50-mode basis against the 1-dof softening law.
    for c in ("paper_s_well", "paper_3d_well"):
        C = R[c]["C50"]
        m, ma = R[c]["M"][[k for k in R[c]["M"] if k.startswith("drill pipe in")][-1]]
        k = kappa(m, ma)
        rows = []
        for t, tr in sorted(C["tracks"].items()):
            zero = [s for s in sorted(tr) if f_of(tr, s) == 0.0]
            if not zero or zero[-1] < 600:
                continue
            start = next(s for s in sorted(tr) if s >= 100 and all(f_of(tr, q) == 0.0 for q in sorted(tr) if q >= s))
            f0 = f_of(tr, 0.0)
            pred = 120 * f0 / math.sqrt(k)
            f200 = f_of(tr, 200.0)
            p200 = math.sqrt(max(f0 ** 2 - k * (200 / 120) ** 2, 0.0))
            rows.append((f0, t, start, pred, f200, p200))
        if not rows:
            out.append(f"{LABEL[c]}, 50 modes: no track stays at 0 Hz up to 600 rpm.")
            continue
        errs = [(abs(a[4] - a[5]) / a[5], a) for a in rows if a[5] > 0 and a[4] > 0]
        good = [e for e, _ in errs if e < 0.01]
        bad = [a for e, a in errs if e >= 0.01]
        shown = [rows[0], rows[len(rows) // 2]] + bad[:3]
        out.append(
            f"{LABEL[c]}, 50 modes: {len(rows)} tracks have a real root (f = 0, α > 0) from some speed up to 600 rpm. "
            f"1-dof softening law f² = f0² − κ (rpm/120)², κ = m_a/(M + m_a) = {k:.3f} (drill pipe, open hole); "
            f"divergence at rpm = 120 f0/√κ. At 200 rpm the law matches {len(good)} of {len(errs)} to within 1 %"
            + (f" (median {100 * sorted(e for e, _ in errs)[len(errs) // 2]:.2f} %)" if errs else "")
            + (f"; {len(bad)} do not (modes that are not pipe lying in the open hole)." if bad else ".")
            + "\n\n" + table(["track", "f at rest (Hz)", "f = 0 from (grid, rpm)", "1-dof divergence (rpm)",
                            "f at 200 rpm (Hz)", "1-dof f at 200 rpm (Hz)"],
                           [[t, f"{f0:.4f}", f"{s:.0f}", f"{p:.0f}", f"{a:.4f}", f"{b:.4f}"]
                            for f0, t, s, p, a, b in shown]))
    mass_rows = []
    same = R["paper_s_well"]["M"] == R["paper_3d_well"]["M"]
    for c in (("paper_s_well",) if same else ("paper_s_well", "paper_3d_well")):
        for kk, (m, ma) in R[c]["M"].items():
            mass_rows.append(["both" if same else LABEL[c], kk, f"{m:.2f}", f"{ma:.2f}", f"{kappa(m, ma):.3f}",
                              f"{flutter_ratio(m, ma):.2f}", f"{2 * math.sqrt(1 / kappa(m, ma)):.2f}"])
    out.append("Section masses per metre used by the 1-dof checks (from the case files):\n\n" + table(
        ["well", "section", "M = ρS + ρ_f πRi² (kg/m)", "m_a (kg/m)", "κ = m_a/(M+m_a)",
         "flutter onset Ω/ω0", "divergence Ω/ω0"], mass_rows))
    return "\n\n".join(out)


def main():
    subprocess.run(["cargo", "build", "--release", "--quiet"], cwd=ROOT, check=True)
    S, R = {}, {}
    for case in ("paper_s_well", "paper_3d_well"):
        print(f"{case} ...", file=sys.stderr, flush=True)
        d = runs(case)
        S[case] = statics(case, d)
        R[case] = campbell_numbers(case, d)
    text = ("Generated by `python3 scripts/reproduction_numbers.py` from the CSV/JSON outputs "
            "(cases as shipped: friction on, 10 modes, 0–600 rpm by 10 rpm, unless a row says otherwise).\n\n"
            + statics_tables(S) + "\n\n" + campbell_tables(R))
    os.makedirs(os.path.dirname(OUT), exist_ok=True)
    with open(os.path.join(os.path.dirname(OUT), "numbers.md"), "w") as f:
        f.write(text + "\n")
    if not replace_block(DOC, BEGIN, END, text, ROOT):
        print(text)


if __name__ == "__main__":
    main()
