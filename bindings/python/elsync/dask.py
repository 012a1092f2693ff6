"""`elsync.dask.sweep`: a sweep on a Dask cluster (`pip install elsync[dask]`), and
`elsync.dask.local_cluster()`: a client on a local cluster of worker processes on the
loopback interface, for examples and tests.

The cells are split into chunks of consecutive indices; `client.map` runs the module-level
function `run_chunk` on each (on a worker, the Rust batch runner with the GIL released), and
the gathered tables make the same DataFrame as `elsync.sweep(spec)`, bit for bit: a cell's
scenario and seeds depend on (spec, cell index) only, never on the worker.
"""

import contextlib
import os
from collections.abc import Iterator
from typing import TYPE_CHECKING, Any

from . import _elsync
from ._frame import frame, spec_text

if TYPE_CHECKING:
    import distributed
    import pandas


def _count(name: str, value: Any, least: int) -> int:
    """`value` as a whole number ≥ `least` for the argument `name` (an int or a numpy
    integer, not a bool), else InputError naming it."""
    if isinstance(value, bool) or not hasattr(value, "__index__"):
        raise _elsync.InputError(
            f"{name} must be a whole number, got {value!r} ({type(value).__name__})"
        )
    if value.__index__() < least:
        raise _elsync.InputError(f"{name} must be ≥ {least}, got {value.__index__()}")
    return value.__index__()


def run_chunk(text: str, source: str, start: int, stop: int) -> dict[str, Any]:
    """The table of cells start..stop of the spec text (what a Dask task runs); the part must
    be non-empty and inside the sweep (InputError otherwise)."""
    return _elsync.sweep_table(text, source, _count("start", start, 0), _count("stop", stop, 0))


def sweep(
    spec: dict[str, Any] | str | os.PathLike[str],
    client: "distributed.Client",
    chunk: int = 64,
    progress: bool = False,
) -> "pandas.DataFrame":
    """Runs the sweep spec (a dict or a path, schemas/sweep.schema.json) on the Dask
    `client`, `chunk` cells per task; every cell is checked here first (InputError naming
    the cell and field, nothing submitted). With progress=True, Dask's progress display
    (a bar in a notebook). Returns the pandas DataFrame of `elsync.sweep(spec)`."""
    chunk = _count("chunk", chunk, 1)
    text, source = spec_text(spec)
    cells = _elsync.sweep_size(text, source)
    starts = list(range(0, cells, chunk))
    stops = [min(s + chunk, cells) for s in starts]
    n = len(starts)
    futures = client.map(run_chunk, [text] * n, [source] * n, starts, stops, pure=False)
    if progress:
        from distributed import progress as show

        show(futures)
    return frame(client.gather(futures))


@contextlib.contextmanager
def local_cluster(workers: int = 2) -> Iterator["distributed.Client"]:
    """A Client on a Dask LocalCluster of `workers` single-threaded worker processes bound to
    the loopback interface (127.0.0.1, nothing reachable from the network) and without a
    dashboard; the cluster closes when the `with` block ends:

        with elsync.dask.local_cluster() as client:
            df = elsync.dask.sweep(spec, client)
    """
    from distributed import Client, LocalCluster

    with (
        LocalCluster(
            n_workers=workers,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
        ) as cluster,
        Client(cluster) as client,
    ):
        yield client
