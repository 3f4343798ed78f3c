"""Every Python example runs and passes its own check.

Each script in `examples/python/` checks one number against an independent reference (a
closed form or a published value) with an assert; here each runs as a subprocess of this
interpreter, from the repository root, and must exit 0 and print its `OK:` line.
"""
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = sorted((ROOT / "examples" / "python").glob("*.py"))


def test_there_are_examples():
    assert len(EXAMPLES) >= 3


@pytest.mark.parametrize("script", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_example_runs_and_checks(script):
    done = subprocess.run(
        [sys.executable, str(script)], cwd=ROOT, capture_output=True, text=True, timeout=300
    )
    assert done.returncode == 0, f"{script.name} exited {done.returncode}\n{done.stdout}\n{done.stderr}"
    assert "OK:" in done.stdout, f"{script.name} printed no OK line\n{done.stdout}"
