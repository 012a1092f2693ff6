"""Type stubs of `elsync.dask`."""

import os
from typing import Any

def run_chunk(text: str, source: str, start: int, stop: int) -> dict[str, Any]:
    """The table of cells start..stop of the spec text (what a Dask task runs)."""

def sweep(
    spec: dict[str, Any] | str | os.PathLike[str],
    client: Any,
    chunk: int = 64,
    progress: bool = False,
) -> Any:
    """Runs the sweep on the Dask client, chunk cells per task; the DataFrame of
    elsync.sweep(spec), bit for bit."""
