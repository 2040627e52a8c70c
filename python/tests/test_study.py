"""A design study: WOB x mud density around the paper S well, 57 cases, serially, on
local processes and on `dask.distributed.LocalCluster(n_workers=2, processes=True)`.

Reference: the serial study itself, row by row. Each case is an independent run of the
same deterministic pipeline (its outputs are the same bytes whatever the process or the
thread count, docs/architecture.md), so the distributed rows must equal the serial rows
exactly (every column but the times `time_s` and `cpu_s`), in input order. One case is made to
fail (the paper S well allowed one Newton iteration, as in tests/integration/static_failure.rs): its
row holds the CLI's SolverError message and every other case completes. Each row's
values are also checked against a direct `drillstring.run` of its case for a sample.

A coarse speed grid (0-600 rpm by 100 rpm) and 6 modes keep the study short (each case
about 0.5 s on an idle core). The WOB stays at or below 55 kN: at 70 kN and above some
mud densities leave the paper S well's static continuation without convergence (a
genuine SolverError, recorded as such by a study, but slow: 900 Newton iterations).
"""

import itertools

import pandas as pd
import pytest

import drillstring

WOBS = [20e3, 25e3, 30e3, 35e3, 40e3, 45e3, 49.05e3, 55e3]
DENSITIES = [1000.0, 1100.0, 1200.0, 1300.0, 1400.0, 1500.0, 1600.0]


@pytest.fixture(scope="module")
def cases(root):
    base = drillstring.Case.from_file(root / "cases/paper_s_well.toml").replace(
        {"campbell": {"modes": 6, "speeds_rpm": {"from": 0.0, "to": 600.0, "step": 100.0}}}
    )
    grid = [
        base.replace({"loads": {"wob": wob}, "fluid": {"density": rho}})
        for wob, rho in itertools.product(WOBS, DENSITIES)
    ]
    failing = base.replace(**{"static.max_iterations": 1, "loads.wob": 50e3, "fluid.density": 1250.0})
    return grid[:20] + [failing] + grid[20:]


@pytest.fixture(scope="module")
def serial(cases, tmp_path_factory):
    path = tmp_path_factory.mktemp("study") / "serial.parquet"
    frame = drillstring.study(cases, parquet=path)
    pd.testing.assert_frame_equal(
        comparable(pd.read_parquet(path)), comparable(frame), check_exact=True, check_dtype=False
    )
    return frame


def comparable(frame):
    """The frame without its wall-clock column, list cells as lists (Parquet gives back
    arrays), None and NaN as None."""

    def cell(v):
        if hasattr(v, "tolist"):
            v = v.tolist()
        if isinstance(v, list):
            return [cell(x) for x in v]
        return None if v is None or (isinstance(v, float) and v != v) else v

    frame = frame.drop(columns=["time_s", "cpu_s"]).reset_index(drop=True)
    return frame.apply(lambda column: column.map(cell)).astype(object)


def test_serial_study_has_one_row_per_case(cases, serial):
    assert len(cases) >= 50
    assert len(serial) == len(cases)
    # The parameters come first, as changed by replace (campbell.* is common to all).
    assert list(serial.columns[:2]) == ["campbell.modes", "campbell.speeds_rpm.from"]
    assert {"loads.wob", "fluid.density", "hook_load", "critical_wob", "error"} <= set(serial.columns)
    failed = serial[serial["error"].notna()]
    assert list(failed.index) == [20]
    assert failed.iloc[0]["error_type"] == "SolverError"
    assert "did not converge" in failed.iloc[0]["error"]
    ok = serial.drop(index=20)
    assert ok["hook_load"].notna().all() and (ok["hook_load"] > 0).all()
    assert list(ok["loads.wob"]) == [w for w, _ in itertools.product(WOBS, DENSITIES)]
    # Physics sanity: at equal WOB a denser mud buoys the string, so the hook load falls.
    for wob, rows in ok.groupby("loads.wob"):
        loads = rows.sort_values("fluid.density")["hook_load"].tolist()
        assert all(a > b for a, b in zip(loads, loads[1:])), wob


def test_rows_equal_a_direct_run(cases, serial):
    for i in (0, 27, len(cases) - 1):
        summary = drillstring.run(cases[i], "campbell").summary
        row = serial.iloc[i]
        for key in ("hook_load", "surface_torque", "instability_onset_rpm", "critical_speeds", "basis_modes"):
            expected, value = summary[key], row[key]
            assert (pd.isna(expected) and pd.isna(value)) or value == expected, key


def test_dask_local_cluster_equals_serial(cases, serial):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        frame = drillstring.study(cases, client=client)
    pd.testing.assert_frame_equal(comparable(frame), comparable(serial), check_exact=True)
    assert frame["error"].notna().sum() == 1


def test_local_processes_equal_serial(cases, serial):
    frame = drillstring.study(cases[15:25], client="processes", processes=2)
    pd.testing.assert_frame_equal(comparable(frame), comparable(serial.iloc[15:25]), check_exact=True)


def test_on_error_raise(cases):
    with pytest.raises(drillstring.SolverError, match="did not converge"):
        drillstring.study(cases[20:22], on_error="raise")
