"""Bad cases raise with the CLI's one-line message.

Reference: the CLI itself. Each test writes a case with one mistake (the mistakes of
tests/integration/bad_input.rs and tests/integration/static_failure.rs), runs the CLI on it (`check` for an
invalid case, `static` for a failed solve) and asserts that the Python exception is of
the right class and that its message is exactly the CLI's stderr line after `error: `.
"""

from pathlib import Path

import pytest

import drillstring

VALID = (Path(__file__).parent / "data" / "bad_input_base.toml").read_text()
SURVEY = "md,inc,azi\n0,0,0\n100,0,0\n200,10,0\n"

MISTAKES = {
    "inner_diameter": ("od = 0.16\nid = 0.07", "od = 0.16\nid = 0.2"),
    "negative_length": ("length = 9.0", "length = -9.0"),
    "unknown_key": ("friction = 0.3", "friction = 0.3\nfricton = 0.2"),
    "too_wide": ("od = 0.16\nid = 0.07", "od = 0.25\nid = 0.07"),
    "missing_survey": ("survey.csv", "no_such_survey.csv"),
    "unknown_material": ("elements = 6", 'elements = 6\nmaterial = "titanium"'),
    "syntax": ("density = 7860.0", "density = = 7860.0"),
    "string_too_long": ("length = 9.0", "length = 250.0"),
}


def cli_message(run_cli, *args):
    done = run_cli(*args)
    assert done.returncode == 1, (done.stdout, done.stderr)
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), done.stderr
    return lines[0][len("error: "):]


@pytest.mark.parametrize("mistake", sorted(MISTAKES))
def test_invalid_case_raises_the_cli_message(mistake, run_cli, tmp_path):
    old, new = MISTAKES[mistake]
    assert old in VALID
    path = tmp_path / "case.toml"
    path.write_text(VALID.replace(old, new, 1))
    (tmp_path / "survey.csv").write_text(SURVEY)
    expected = cli_message(run_cli, "check", path)
    assert str(path) in expected
    with pytest.raises(drillstring.CaseError) as info:
        drillstring.Case.from_file(path)
    assert str(info.value) == expected
    # The same text given as TOML (named by the same path) raises the same message.
    with pytest.raises(drillstring.CaseError) as info:
        drillstring.Case.from_toml(path.read_text(), path)
    assert str(info.value) == expected


def test_missing_case_file(run_cli, tmp_path):
    path = tmp_path / "no_such_case.toml"
    expected = cli_message(run_cli, "check", path)
    with pytest.raises(drillstring.CaseError) as info:
        drillstring.Case.from_file(path)
    assert str(info.value) == expected


def test_replace_with_a_bad_value_raises(tmp_path):
    path = tmp_path / "case.toml"
    path.write_text(VALID)
    (tmp_path / "survey.csv").write_text(SURVEY)
    case = drillstring.Case.from_file(path)
    with pytest.raises(drillstring.CaseError, match=r"string\[1\]|string"):
        case.replace(**{"string.0.length": -1.0})


def test_failed_static_solve_raises_solver_error(root, run_cli, tmp_path):
    """The paper S well allowed one Newton iteration cannot converge (tests/integration/static_failure.rs)."""
    text = (root / "cases/paper_s_well.toml").read_text()
    assert "max_iterations = 200" in text
    survey = (root / "cases/paper_s_well_survey.csv").resolve()
    text = text.replace("max_iterations = 200", "max_iterations = 1").replace(
        'survey = "paper_s_well_survey.csv"', f'survey = "{survey}"'
    )
    path = tmp_path / "one_iteration.toml"
    path.write_text(text)
    expected = cli_message(run_cli, "static", path, "--no-plots", "-o", tmp_path / "out")
    assert "did not converge" in expected
    with pytest.raises(drillstring.SolverError) as info:
        drillstring.run(drillstring.Case.from_file(path), "static")
    assert str(info.value) == expected
    # A SolverError is a DrillstringError, not a CaseError.
    assert isinstance(info.value, drillstring.DrillstringError)
    assert not isinstance(info.value, drillstring.CaseError)


def test_bad_options_raise_like_the_cli(root, run_cli, tmp_path):
    case = root / "cases/paper_s_well.toml"
    expected = cli_message(run_cli, "modal", case, "--modes", "0", "--no-plots", "-o", tmp_path)
    with pytest.raises(drillstring.CaseError) as info:
        drillstring.run(case, "modal", modes=0)
    assert str(info.value) == expected
    with pytest.raises(ValueError, match="command must be"):
        drillstring.run(case, "dynamics")
