"""examples/python/networked_arms.py runs in the venv and writes its PNG."""

import re
import subprocess
import sys
from pathlib import Path

import elsync

EXAMPLE = Path(__file__).resolve().parent.parent / "examples/python/networked_arms.py"


def test_example_writes_its_plot(tmp_path):
    done = subprocess.run(
        [sys.executable, str(EXAMPLE), str(tmp_path / "out")],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    png = tmp_path / "out" / "networked_arms.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert png.stat().st_size > 10_000  # a rendered figure, not an empty canvas
    followers = re.findall(r"^follower (\S+): final", done.stdout, flags=re.MULTILINE)
    assert followers == ["1", "2", "3", "4", "5"]
    bound = float(re.search(r"k_c2 bound \(optimal P, κ = [\d.]+\): ([\d.]+)", done.stdout)[1])
    from_gains = elsync.gains(_example_graph(), p="optimal").p["optimal"].kc2_bound
    assert abs(bound - from_gains) <= 5e-4  # printed with 3 decimals


def _example_graph() -> dict:
    sys.path.insert(0, str(EXAMPLE.parent))
    try:
        import networked_arms
    finally:
        sys.path.pop(0)
    return networked_arms.graph()
