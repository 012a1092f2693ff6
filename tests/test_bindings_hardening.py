"""The Python bindings under hostile input: a NaN in a dict is named by its field
path, and Ctrl-C stops a running `elsync.simulate`."""

import _thread
import json
import signal
import threading
import time

import pytest

import elsync
import elsync.dask


def test_a_nan_in_a_dict_names_its_field_path():
    with pytest.raises(elsync.InputError, match=r"field `gains\.kc2` is not a finite number"):
        elsync.simulate({"gains": {"kc2": float("nan")}})
    with pytest.raises(elsync.InputError, match=r"field `initial\.agents\.1\.q\[1\]`"):
        elsync.simulate(
            {"initial": {"kind": "explicit", "agents": {"1": {"q": [0.0, float("inf")]}}}}
        )


def test_a_dict_that_contains_itself_is_an_input_error():
    # Searching it for NaNs recursed without a bound: a native stack overflow killed Python.
    looped = {"horizon": 0.05}
    looped["robots"] = looped
    with pytest.raises(elsync.InputError, match=r"nested more than 128 levels deep"):
        elsync.simulate(looped)
    deep = [0.0]
    for _ in range(20_000):
        deep = [deep]
    with pytest.raises(elsync.InputError, match=r"field `edges\[0\](\[0\])+` is nested"):
        elsync.gains({"leader": 0, "followers": [1], "edges": deep})


def test_ctrl_c_stops_a_running_simulation():
    # 2e7 RK4 steps: minutes of work, stopped by the interrupt after 0.2 s. Without the
    # signal check the call would run to its end and only then see the interrupt.
    long = {"horizon": 2000.0, "output": {"csv_interval": 1.0}}
    # A process started in the background by a non-interactive shell inherits SIGINT
    # ignored, and Python then installs no handler for it: interrupt_main does nothing there.
    # Ctrl-C as a user sends it needs Python's handler, so the test installs it.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(0.2, _thread.interrupt_main)
    timer.start()
    result = None
    try:
        with pytest.raises(KeyboardInterrupt):
            result = elsync.simulate(long)
    finally:
        timer.cancel()
        signal.signal(signal.SIGINT, previous)
    assert result is None, "the run was interrupted, not finished"


def test_a_sweep_spec_file_is_read_as_the_cli_reads_it(tmp_path):
    # /dev/zero was read by Python's open().read() until memory ran out.
    with pytest.raises(elsync.InputError, match=r"cannot read /dev/zero: not a regular file"):
        elsync.sweep("/dev/zero")
    with pytest.raises(elsync.InputError, match=r"not a regular file"):
        elsync.sweep(tmp_path)
    with pytest.raises(elsync.InputError, match=r"cannot read /no/such/spec\.json"):
        elsync.sweep("/no/such/spec.json")
    with pytest.raises(elsync.InputError, match=r"spec must be a dict or a path, got int"):
        elsync.sweep(3)


def test_a_nan_in_a_sweep_dict_names_its_field_path():
    # json.dumps wrote NaN, and the message was only "<sweep dict>:1:147: expected value".
    spec = {"axes": [{"path": "gains.kc2", "values": [10.0, float("nan")]}]}
    with pytest.raises(elsync.InputError, match=r"field `axes\[0\]\.values\[1\]` is not a finite"):
        elsync.sweep(spec)


def test_a_sweep_over_the_table_limit_is_refused_before_it_runs():
    spec = {"axes": [{"path": "gains.kc2", "range": {"low": 1, "high": 2, "count": 10**7}}]}
    with pytest.raises(elsync.InputError, match=r"10000000 cells × 166 columns .* limit"):
        elsync.sweep(spec)


def test_a_chunk_of_a_sweep_too_large_to_hold_whole_runs():
    """What a Dask worker runs (elsync.dask.run_chunk): two cells of a 200,000-cell sweep,
    whose whole table (3.2e7 values) one machine would refuse."""
    spec = {
        "base": {
            "horizon": 0.02,
            "output": {"csv_interval": 0.01},
            "mode": {"kind": "continuous", "integrator": {"kind": "rk4", "dt": 2e-3}},
        },
        "axes": [{"path": "gains.kc2", "range": {"low": 5, "high": 80, "count": 200_000}}],
    }
    text = json.dumps(spec)
    with pytest.raises(elsync.InputError, match=r"200000 cells × 166 columns .* limit"):
        elsync.sweep(spec)
    table = elsync.dask.run_chunk(text, "<test>", 0, 2)
    assert table["cells"] == 2
    assert table["data"]["status"] == ["ok", "ok"]


@pytest.mark.parametrize("value", [0.0, -1.0, float("nan"), float("inf"), -float("inf")])
@pytest.mark.parametrize("name", ["gap", "max_seconds"])
def test_a_bad_search_setting_raises_input_error(name, value):
    with pytest.raises(elsync.InputError, match=rf"^{name}: expected a positive finite number"):
        elsync.gains(p="optimal", **{name: value})


def test_ctrl_c_cancels_a_running_sweep_between_cells():
    """elsync.sweep ran every cell (18 s) before it saw the interrupt; now it stops between
    cells, the running ones at their next step. 400 cells of 2 s of RK4 at 0.1 ms (2e4 steps
    each, about 20 s on one core) are interrupted after 0.3 s; the call must return within
    5 s of that (the slack covers a loaded CI machine, far below the sweep's length)."""
    spec = {
        "base": {"horizon": 2.0, "output": {"csv_interval": 0.5}},
        "axes": [{"path": "gains.kc2", "range": {"low": 5, "high": 80, "count": 400}}],
    }
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(0.3, _thread.interrupt_main)
    start = time.monotonic()
    timer.start()
    result = None
    try:
        with pytest.raises(KeyboardInterrupt):
            result = elsync.sweep(spec)
    finally:
        timer.cancel()
        signal.signal(signal.SIGINT, previous)
    assert result is None, "the sweep was interrupted, not finished"
    assert time.monotonic() - start < 5.3


@pytest.mark.parametrize(("start", "stop"), [(0, 0), (3, 2), (2, 5), (5, 6)])
def test_run_chunk_refuses_an_empty_or_outside_part(start, stop):
    """run_chunk(…, 3, 2) and (…, 0, 0) returned an empty table and (…, 2, 5) of a 3-cell
    sweep a short one, silently."""
    spec = {
        "base": {"horizon": 0.02, "output": {"csv_interval": 0.01}},
        "axes": [{"path": "gains.kc2", "values": [5, 10, 20]}],
    }
    with pytest.raises(elsync.InputError, match=rf"^cells {start}\.\.{stop} are not a part of"):
        elsync.dask.run_chunk(json.dumps(spec), "<test>", start, stop)
