"""The Python bindings under hostile input (issue 12): a NaN in a dict is named by its field
path, and Ctrl-C stops a running `elsync.simulate`."""

import _thread
import signal
import threading

import pytest

import elsync


def test_a_nan_in_a_dict_names_its_field_path():
    with pytest.raises(elsync.InputError, match=r"field `gains\.kc2` is not a finite number"):
        elsync.simulate({"gains": {"kc2": float("nan")}})
    with pytest.raises(elsync.InputError, match=r"field `initial\.agents\.1\.q\[1\]`"):
        elsync.simulate(
            {"initial": {"kind": "explicit", "agents": {"1": {"q": [0.0, float("inf")]}}}}
        )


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
