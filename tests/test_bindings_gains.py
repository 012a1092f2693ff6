"""`elsync.gains`' optimal P from Python: the gap tolerance and the time budget are
arguments, the result carries the certified value, bound and gap, and a bad tolerance is a
ValueError naming the argument."""

import math

import pytest

import elsync

#: A directed ring of 12 followers, the leader pinning follower 1.
RING = {
    "leader": 0,
    "followers": list(range(1, 13)),
    "edges": [{"from": 0, "to": 1}] + [{"from": k, "to": k % 12 + 1} for k in range(1, 13)],
}


def solve_of(report):
    """The optimiser's report of the optimal P's entry of `report["p"]`."""
    (optimal,) = [p for p in report["p"] if p["sdp"] is not None]
    return optimal["sdp"]["solve"]


@pytest.mark.parametrize("gap", [1e-3, 1e-6])
def test_the_optimal_p_is_certified_at_the_requested_gap(gap):
    gains = elsync.gains(RING, p="optimal", gap=gap, max_seconds=30)
    s = solve_of(gains.to_dict())
    certificate = gains.p["optimal"].certificate
    assert (certificate.value, certificate.bound, certificate.gap) == (
        s["value"],
        s["bound"],
        s["gap"],
    )
    assert s["stop"] == "gap"
    assert s["gap"] <= gap
    # value ≤ bound up to the bound's rounding (n·u·‖Q‖ ≈ 12 · 2.2e-16 · 4, far below 1e-12).
    assert s["value"] <= s["bound"] * (1 + 1e-12)
    assert s["gap"] == pytest.approx((s["bound"] - s["value"]) / s["value"], rel=1e-12)
    assert s["value"] >= s["warm_start_value"] > 0


@pytest.mark.parametrize("name", ["gap", "max_seconds"])
@pytest.mark.parametrize("bad", [0.0, -1e-4, math.nan, math.inf])
def test_a_bad_tolerance_or_budget_raises_value_error_naming_it(name, bad):
    with pytest.raises(ValueError, match=name):
        elsync.gains(RING, p="optimal", **{name: bad})
