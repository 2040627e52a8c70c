#!/usr/bin/env python3
"""Writes the paper S well in field units from the SI case (standard library only):

- cases/paper_s_well_oilfield.toml + cases/paper_s_well_oilfield_survey.csv: the whole
  case in the oilfield system (ft, in, klbf, kft.lbf, ppg, lbm/ft3, psi, lbf/in, ...),
  the survey in ft (header `md_ft`);
- tests/cases/paper_s_well_mixed_units.toml: the same case with no [units] table, each
  value carrying its own unit, mixing oilfield and metric spellings.

Each number is the SI value divided by the exact factor of its unit (the same factors
as src/case/units.rs, NIST SP 811 Appendix B), written with Python's shortest
round-trip repr, so reading it back gives the SI value to a few units in the last place.

Run: python3 scripts/make_unit_cases.py
"""

import csv
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
FT, IN, LBM, LBF, GAL = 0.3048, 0.0254, 0.45359237, 4.4482216152605, 3.785411784e-3
UNITS = {
    "ft": FT,
    "in": IN,
    "mm": 1e-3,
    "m": 1.0,
    "klbf": 1e3 * LBF,
    "kN": 1e3,
    "kft.lbf": 1e3 * FT * LBF,
    "ft.lbf": FT * LBF,
    "ppg": LBM / GAL,
    "lbm/ft3": LBM / FT**3,
    "psi": LBF / IN**2,
    "GPa": 1e9,
    "cSt": 1e-6,
    "lbf/in": LBF / IN,
    "kN/m": 1e3,
    "1/ft": 1 / FT,
    "ft/s2": FT,
    "m/s2": 1.0,
    "1/s": 1.0,
    "s": 1.0,
}


def v(si, unit):
    """The SI value in `unit`: the fewest digits that read back within 2 units in the
    last place (222.4 mm rather than 222.39999999999998 mm)."""
    x = si / UNITS[unit]
    for p in range(1, 18):
        text = "%.*g" % (p, x)
        if abs(float(text) - x) <= 2.3e-16 * abs(x):
            return repr(float(text))
    return repr(x)


def s(si, unit):
    """The SI value as a string with its unit."""
    return f'"{v(si, unit)} {unit}"'


def main():
    case = tomllib.loads((ROOT / "cases/paper_s_well.toml").read_text())

    # Survey in feet.
    rows = list(csv.DictReader(open(ROOT / "cases/paper_s_well_survey.csv")))
    with open(ROOT / "cases/paper_s_well_oilfield_survey.csv", "w") as f:
        f.write("md_ft,inc_deg,azi_deg\n")
        for r in rows:
            f.write(f"{v(float(r['md']), 'ft')},{r['inc']},{r['azi']}\n")

    for mixed in (False, True):
        out = []
        w = out.append
        if mixed:
            w("# The paper's S well (cases/paper_s_well.toml) with every value carrying its own")
            w("# unit, oilfield and metric spellings mixed, no [units] table.")
            w("# Written by scripts/make_unit_cases.py; tests/integration/field_units_paper_s_well.rs")
            w("# checks that it gives the SI case's results.")
        else:
            w("# The paper's S well (cases/paper_s_well.toml) entirely in oilfield units, the")
            w("# survey in feet. Written by scripts/make_unit_cases.py from the SI case (each")
            w("# number is the SI value over its exact unit factor, hence the many digits);")
            w("# tests/field_units_paper_s_well.rs checks that it gives the SI case's results.")
            w("#")
            w("# Run:  drillstring campbell cases/paper_s_well_oilfield.toml")
        w("")
        w(f'name = "{case["name"]}_{"mixed_units" if mixed else "oilfield"}"')
        w("")
        if not mixed:
            w("[units]")
            w('system = "oilfield"   # ft, in, ppg, lbm/ft3, psi, lbf/in, ft/s2, ...')
            w('force = "klbf"        # oilfield force is lbf or klbf: named here')
            w('torque = "kft.lbf"    # likewise ft.lbf or kft.lbf')
            w("")
        w("[well]")
        w('survey = "../../cases/paper_s_well_survey.csv"' if mixed
          else 'survey = "paper_s_well_oilfield_survey.csv"   # header md_ft,inc_deg,azi_deg')
        for i, sec in enumerate(case["well"]["sections"]):
            w("")
            w("[[well.sections]]")
            w(f'name = "{sec["name"]}"')
            if mixed:
                w(f"bottom_md = {s(sec['bottom_md'], 'ft' if i % 2 == 0 else 'm')}")
                w(f"diameter = {s(sec['diameter'], 'in' if i % 2 == 0 else 'mm')}")
            else:
                w(f"bottom_md = {v(sec['bottom_md'], 'ft')}")
                w(f"diameter = {v(sec['diameter'], 'in')}")
            w(f"friction = {sec['friction']}")
        m = case["materials"]["steel"]
        w("")
        w("[materials.steel]")
        if mixed:
            w(f"density = {s(m['density'], 'lbm/ft3')}")
            w(f"young_modulus = {s(m['young_modulus'], 'GPa')}")
        else:
            w(f"density = {v(m['density'], 'lbm/ft3')}            # lbm/ft3")
            w(f"young_modulus = {v(m['young_modulus'], 'psi')}      # psi")
        w(f"poisson_ratio = {m['poisson_ratio']}")
        w(f"shear_factor = {m['shear_factor']}")
        fl = case["fluid"]
        w("")
        w("[fluid]")
        if mixed:
            w(f"density = {s(fl['density'], 'ppg')}")
            w(f"kinematic_viscosity = {s(fl['kinematic_viscosity'], 'cSt')}")
        else:
            w(f"density = {v(fl['density'], 'ppg')}               # ppg")
            w(f"kinematic_viscosity = {v(fl['kinematic_viscosity'], 'cSt')}       # cSt")
        w(f"friction_factor = {fl['friction_factor']}")
        c = case["contact"]
        w("")
        w("[contact]")
        if mixed:
            w(f"stiffness = {s(c['stiffness'], 'kN/m')}")
            w(f"regularization = {s(c['regularization'], '1/ft')}")
        else:
            w(f"stiffness = {v(c['stiffness'], 'lbf/in')}             # lbf/in")
            w(f"regularization = {v(c['regularization'], '1/ft')}       # 1/ft")
        d = case["damping"]
        w("")
        w("[damping]")
        w(f"mass = {s(d['mass'], '1/s') if mixed else d['mass']}")
        w(f"stiffness = {s(d['stiffness'], 's') if mixed else d['stiffness']}")
        lo = case["loads"]
        w("")
        w("[loads]")
        if mixed:
            w(f"gravity = {s(lo['gravity'], 'm/s2')}")
            w(f"wob = {s(lo['wob'], 'kN')}")
            w(f"tob = {s(lo['tob'], 'kft.lbf')}")
        else:
            w(f"gravity = {v(lo['gravity'], 'ft/s2')}           # ft/s2")
            w(f"wob = {v(lo['wob'], 'klbf')}                # klbf")
            w(f"tob = {v(lo['tob'], 'kft.lbf')}               # kft.lbf")
        for i, comp in enumerate(case["string"]):
            w("")
            w("[[string]]")
            for k in ("type", "name"):
                w(f'{k} = "{comp[k]}"')
            if "count" in comp:
                w(f"count = {comp['count']}")
            if mixed:
                w(f"length = {s(comp['length'], 'ft' if i % 2 else 'm')}")
                w(f"od = {s(comp['od'], 'in' if i % 2 else 'mm')}")
                w(f"id = {s(comp['id'], 'mm' if i % 2 else 'in')}")
            else:
                w(f"length = {v(comp['length'], 'ft')}")
                w(f"od = {v(comp['od'], 'in')}")
                w(f"id = {v(comp['id'], 'in')}")
            w(f"elements = {comp['elements']}")
            if "tool_joint" in comp:
                tj = comp["tool_joint"]
                if mixed:
                    w(f"tool_joint = {{ length = {s(tj['length'], 'in')}, "
                      f"od = {s(tj['od'], 'in')}, id = {s(tj['id'], 'mm')} }}")
                else:
                    w(f"tool_joint = {{ length = {v(tj['length'], 'ft')}, "
                      f"od = {v(tj['od'], 'in')}, id = {v(tj['id'], 'in')} }}")
        st = case["static"]
        w("")
        w("[static]")
        for k in ("friction", "tension_stiffening"):
            w(f"{k} = {str(st[k]).lower()}")
        w(f"tolerance = {st['tolerance']}")
        w(f"max_iterations = {st['max_iterations']}")
        cb = case["campbell"]
        r = cb["speeds_rpm"]
        w("")
        w("[campbell]")
        w(f"speeds_rpm = {{ from = {r['from']}, to = {r['to']}, step = {r['step']} }}")
        w(f"modes = {cb['modes']}")
        w(f"excitation_orders = {cb['excitation_orders']}")
        path = ROOT / ("tests/cases/paper_s_well_mixed_units.toml" if mixed
                       else "cases/paper_s_well_oilfield.toml")
        path.write_text("\n".join(out) + "\n")
        print("wrote", path.relative_to(ROOT))


if __name__ == "__main__":
    main()
