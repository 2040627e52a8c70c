"""Shared fixtures: the repository, the CLI binary (built by `cargo build --release`,
which `scripts/test` has run before pytest) and a runner for it."""

import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def cli():
    """The path of the CLI binary: $DRILLSTRING_BIN, or target/release/drillstring
    (built here when missing)."""
    path = Path(os.environ.get("DRILLSTRING_BIN", ROOT / "target" / "release" / "drillstring"))
    if not path.exists():
        subprocess.run(["cargo", "build", "--release", "--bin", "drillstring"], cwd=ROOT, check=True)
    return path


@pytest.fixture
def run_cli(cli):
    """Runs the CLI from the repository root; returns the CompletedProcess."""

    def run(*args):
        return subprocess.run([str(cli), *map(str, args)], cwd=ROOT, capture_output=True, text=True)

    return run
