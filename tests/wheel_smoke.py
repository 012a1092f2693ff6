"""The smoke test of the installed wheel (run by scripts/wheel-smoke in a fresh venv, not by
pytest): `python wheel_smoke.py core|extras OUT`. `core` runs with numpy alone, `extras` after
`pip install elsync[plot,dask]`; each check fails with an AssertionError or the exception."""

import sys
from pathlib import Path

import elsync

#: 0.5 s of the paper's example at RK4 1 ms, recorded every 0.05 s: fast.
SHORT = {
    "horizon": 0.5,
    "mode": {"kind": "continuous", "integrator": {"kind": "rk4", "dt": 1e-3}},
    "output": {"csv_interval": 0.05},
}


def core() -> None:
    assert "site-packages" in elsync.__file__, elsync.__file__
    g = elsync.gains(kc2=40)
    assert g.l_plus_b.shape == (4, 4) and g.p["optimal"].theorem_satisfied
    r = elsync.Scenario(SHORT).run()
    assert r.q.shape == (11, 4, 2) and r.errors["position"].shape == (11, 4)
    try:
        elsync.Scenario({"horizon": -1.0})
    except elsync.InputError as e:
        assert "`horizon`" in str(e), e
    else:
        raise AssertionError("a negative horizon was accepted")
    try:
        r.to_pandas()
    except ImportError as e:
        assert "elsync[plot]" in str(e), e
    else:
        raise AssertionError("to_pandas worked without pandas: is the venv fresh?")


def extras(out: Path) -> None:
    from distributed import Client, LocalCluster

    import elsync.dask

    r = elsync.Scenario(SHORT).run()
    assert r.to_pandas().shape[0] == 11 * 4 * 2
    assert r.to_xarray().q.dims == ("time", "follower", "joint")
    r.plot().savefig(out / "smoke.png")
    assert (out / "smoke.png").stat().st_size > 10_000
    spec = {"base": SHORT, "axes": [{"path": "gains.kc2", "values": [6, 40]}]}
    with LocalCluster(n_workers=1, processes=False) as cluster, Client(cluster) as client:
        table = elsync.dask.sweep(spec, client, chunk=1)
    assert table.equals(elsync.sweep(spec)), table


if __name__ == "__main__":
    {"core": lambda: core(), "extras": lambda: extras(Path(sys.argv[2]))}[sys.argv[1]]()
    print(f"wheel smoke test ({sys.argv[1]}): passed")
