"""Every build that CI makes resolves the same features for each dependency.

`cargo test --workspace` resolves features over all members and their dev-dependencies;
`cargo build -p elsync` (scripts/check-report, scripts/paper-example) and maturin's build of
`-p elsync-python` (scripts/build-bindings) over one package's normal dependencies. A crate
whose features differ between them is compiled twice, with everything that depends on it;
workspace-hack/Cargo.toml turns on the union. This test fails when a dependency change brings
a difference back, and names the features to add there.
"""

import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
LINE = re.compile(r"^(\S+) (v\S+)(?: \(.*?\))? \[(.*)\]$")


def features(*selection: str) -> dict[tuple[str, str], frozenset[str]]:
    """Package (name, version) → its resolved features, from `cargo tree`."""
    out = subprocess.run(
        [
            "cargo",
            "tree",
            "--offline",
            "--locked",
            "--prefix",
            "none",
            "-f",
            "{p} [{f}]",
            *selection,
        ],
        cwd=ROOT,
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    resolved = {}
    for line in out.splitlines():
        match = LINE.match(line.removesuffix(" (*)"))
        if match:
            resolved[(match[1], match[2])] = frozenset(filter(None, match[3].split(",")))
    return resolved


@pytest.mark.parametrize("package", ["elsync", "elsync-python", "elsync-gains"])
def test_a_package_build_resolves_the_features_of_the_test_build(package):
    workspace = features("--workspace", "-e", "normal,build,dev")
    alone = features("-p", package, "-e", "normal,build")
    assert alone, f"cargo tree listed nothing for {package}"
    differing = {
        f"{name} {version}": sorted(workspace[(name, version)] ^ own)
        for (name, version), own in alone.items()
        if workspace[(name, version)] != own
    }
    assert not differing, (
        f"`cargo build -p {package}` resolves other features than `cargo test --workspace` "
        f"(so CI compiles these crates twice); add them to workspace-hack/Cargo.toml: {differing}"
    )
