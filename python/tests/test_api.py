"""The Case API (dict round trip, nested and dotted replace) and the GIL release.

References: the case file itself (a dict round trip must give the same case, hence the
same files as the file), the documented semantics of `Case.replace` (docs/python.md),
and for the GIL: a Python thread must keep running while Rust computes (with the GIL
held it could not run at all during the call: checked by building the module with the
release of the GIL taken out, when this test fails).
"""

import threading
import time

import pytest

import drillstring


@pytest.fixture(scope="module")
def case(root):
    return drillstring.Case.from_file(root / "cases/paper_s_well.toml")


def test_dict_round_trip_gives_the_same_files(case, root):
    again = drillstring.Case.from_dict(case.to_dict(), root / "cases/paper_s_well.toml")
    assert again == case
    assert again.to_toml() != case.to_toml()  # regenerated text, comments gone
    a, b = drillstring.run(case, "static"), drillstring.run(again, "static")
    for name, text in a.files.items():
        if name != "summary.json":
            assert b.files[name] == text, name


def test_replace_nested_dotted_and_lists(case):
    changed = case.replace({"loads": {"wob": 80e3}}, **{"fluid.density": 1300.0, "string.0.length": 0.35})
    d, original = changed.to_dict(), case.to_dict()
    assert d["loads"] == {**original["loads"], "wob": 80e3}  # the table merged, not replaced
    assert d["fluid"]["density"] == 1300.0
    assert d["string"][0]["length"] == 0.35 and d["string"][1] == original["string"][1]
    assert changed.params == {"loads.wob": 80e3, "fluid.density": 1300.0, "string.0.length": 0.35}
    assert case.to_dict() == original  # the case itself is unchanged
    assert changed.replace(name="v2").params == {**changed.params, "name": "v2"}
    with pytest.raises(KeyError, match="string.99"):
        case.replace(**{"string.99.length": 1.0})


def test_replace_result_matches_the_edited_file(case, root, tmp_path):
    """A replaced value gives the run of a file edited by hand to that value."""
    text = (root / "cases/paper_s_well.toml").read_text()
    assert "wob = 49050.0" in text
    path = root / "cases" / "paper_s_well.toml"
    edited = drillstring.Case.from_toml(text.replace("wob = 49050.0", "wob = 60000.0"), path)
    a = drillstring.run(edited, "static").files["static_nodes.csv"]
    b = drillstring.run(case.replace({"loads": {"wob": 60e3}}), "static").files["static_nodes.csv"]
    assert a == b


def test_replace_takes_a_load_table_against_rpm(case):
    """A table where the case has a number replaces it (docs/speed-dependent-loads.md)."""
    table = {"rpm": [0.0, 600.0], "value": [60e3, 40e3]}
    changed = case.replace({"loads": {"wob": table}})
    assert changed.to_dict()["loads"]["wob"] == table
    assert changed.params == {"loads.wob.rpm": [0.0, 600.0], "loads.wob.value": [60e3, 40e3]}
    lines = drillstring.run(changed, "static").files["loads.csv"].splitlines()
    assert lines[0] == "speed_rpm,wob,tob,hook_load,surface_torque,max_contact_force,buckled"
    assert [line.split(",")[:2] for line in lines[1:]] == [["0", "60000"], ["600", "40000"]]


def test_gil_is_released_while_rust_runs(case):
    done = threading.Event()

    def work():
        # Five runs of the modal stage (about 0.2 s each since the buckling stage runs
        # beside the basis), so that the loop below has about a second to tick in.
        for _ in range(5):
            drillstring.run(case, "modal", threads=1)
        done.set()

    worker = threading.Thread(target=work)
    start = time.perf_counter()
    worker.start()
    ticks = 0
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    worker.join()
    elapsed = time.perf_counter() - start
    # About a second of Rust: with the GIL held this loop could not tick while it ran.
    assert elapsed > 0.2
    assert ticks > 0.3 * elapsed / 0.002, (ticks, elapsed)
