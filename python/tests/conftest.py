"""Shared fixtures: the repository root and the command-line binary built by cargo."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def root() -> pathlib.Path:
    return ROOT


@pytest.fixture(scope="session")
def cli():
    """Runs the smartbeam binary (SMARTBEAM_BIN, or target/release/smartbeam) in the
    repository root; returns the CompletedProcess."""
    binary = os.environ.get("SMARTBEAM_BIN", str(ROOT / "target" / "release" / "smartbeam"))
    if not os.path.exists(binary):
        pytest.fail(f"{binary} not found: build it with cargo build --release (or set SMARTBEAM_BIN)")

    def run(*args, check=True):
        done = subprocess.run(
            [binary, *args], cwd=ROOT, capture_output=True, text=True, timeout=600
        )
        if check and done.returncode != 0:
            raise AssertionError(f"smartbeam {' '.join(args)}: exit {done.returncode}\n{done.stderr}")
        return done

    return run
