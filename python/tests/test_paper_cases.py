"""The Python results are the CLI's files, for both paper cases.

Reference: the CLI itself (`drillstring campbell <case> --no-plots -o <dir>`), run on the
same case file into a temporary directory. Both sides call the same library function
(`report::outputs::Outputs::execute`), so the comparison is exact: every CSV byte for
byte, `summary.json` key by key except `timings_s` (wall-clock seconds, different on
every run, of the same stages), and every DataFrame cell equal to the number parsed from
the CLI's text (float equality, no tolerance: "the same numbers, to the last digit").
"""

import csv
import json
import math

import pytest

import drillstring

CASES = ["cases/paper_s_well.toml", "cases/paper_3d_well.toml"]
TABLES = [
    "mesh_nodes",
    "static_nodes",
    "static_elements",
    "buckling",
    "modes",
    "campbell",
    "critical_speeds",
    "instability",
]


def without_timings(text):
    summary = json.loads(text)
    timings = summary.pop("timings_s")
    return summary, set(timings)


@pytest.mark.parametrize("case_file", CASES)
def test_campbell_equals_the_cli_files(case_file, root, run_cli, tmp_path):
    cli_dir, py_dir = tmp_path / "cli", tmp_path / "py"
    done = run_cli("campbell", case_file, "--no-plots", "-o", cli_dir)
    assert done.returncode == 0, done.stderr

    result = drillstring.run(drillstring.Case.from_file(root / case_file), "campbell")
    result.save(py_dir)

    cli_files = sorted(p.name for p in cli_dir.iterdir())
    py_files = sorted(p.name for p in py_dir.iterdir())
    assert py_files == cli_files
    assert sorted(f"{t}.csv" for t in TABLES) + ["summary.json"] == sorted(cli_files)
    for name in cli_files:
        cli_text = (cli_dir / name).read_text()
        py_text = (py_dir / name).read_text()
        if name == "summary.json":
            assert without_timings(py_text) == without_timings(cli_text)
            assert result.summary == json.loads(py_text)
        else:
            assert py_text == cli_text, name

    # Every DataFrame cell equals the CLI's written number (or text).
    for table in TABLES:
        frame = getattr(result, table)
        with open(cli_dir / f"{table}.csv", newline="") as f:
            rows = list(csv.reader(f))
        assert list(frame.columns) == rows[0], table
        assert len(frame) == len(rows) - 1, table
        for column, name in enumerate(rows[0]):
            values = frame[name].tolist()
            for r, row in enumerate(rows[1:]):
                token, value = row[column], values[r]
                try:
                    expected = float(token)
                except ValueError:
                    assert str(value) == token, (table, name, r)
                    continue
                if math.isnan(expected):
                    assert math.isnan(value), (table, name, r)
                else:
                    assert float(value) == expected, (table, name, r, token, value)


def test_static_command_writes_the_static_files_only(root, run_cli, tmp_path):
    case_file = CASES[0]
    done = run_cli("static", case_file, "--no-plots", "-o", tmp_path / "cli")
    assert done.returncode == 0, done.stderr
    result = drillstring.run(root / case_file, "static")
    result.save(tmp_path / "py")
    names = sorted(p.name for p in (tmp_path / "cli").iterdir())
    assert sorted(p.name for p in (tmp_path / "py").iterdir()) == names
    for name in names:
        if name != "summary.json":
            assert (tmp_path / "py" / name).read_text() == (tmp_path / "cli" / name).read_text()
    assert "modes" not in result.tables
    with pytest.raises(AttributeError, match="modes.csv is not an output"):
        result.modes


def test_modes_override_and_plots(root, run_cli, tmp_path):
    """`modes=` is `--modes`; `save(plots=True)` draws the CLI's figures."""
    case_file = CASES[0]
    done = run_cli("modal", case_file, "--modes", "6", "-o", tmp_path / "cli")
    assert done.returncode == 0, done.stderr
    result = drillstring.run(root / case_file, "modal", modes=6)
    result.save(tmp_path / "py", plots=True)
    names = sorted(p.name for p in (tmp_path / "cli").iterdir())
    assert sorted(p.name for p in (tmp_path / "py").iterdir()) == names
    assert any(n.endswith(".svg") for n in names)
    assert (tmp_path / "py" / "modes.csv").read_text() == (tmp_path / "cli" / "modes.csv").read_text()
    assert result.summary["basis_modes_requested"] == 6
