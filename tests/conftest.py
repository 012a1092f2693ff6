"""What several test files share: running an example script as its own process."""

import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parent.parent / "examples" / "python"


@pytest.fixture
def run_example(tmp_path):
    """Runs examples/python/NAME with `--tiny`, writing into tmp_path/out; returns the finished
    process (its stdout and stderr as text), asserting that it exited 0."""

    def run(name: str) -> subprocess.CompletedProcess:
        done = subprocess.run(
            [sys.executable, str(EXAMPLES / name), str(tmp_path / "out"), "--tiny"],
            capture_output=True,
            text=True,
            timeout=600,  # a LocalCluster of 2 processes starts slowly on a loaded machine
        )
        assert done.returncode == 0, done.stderr
        return done

    return run
