"""Tests of the repaired design's claims (repair_checks, docs/repaired_design.md): the true ones
are proven, the deliberately false one and injected mistakes fail with a real gap."""

import json

import pytest

from elsync_symbolic import repair_checks, verdict, verify

#: rp-04.* involve the plant's ż; their sympy proof is time-bounded and may fall back to the
#: sampled verdict on a loaded machine (the committed verdicts are `exact`).
HEAVY = {"rp-04.1", "rp-04.2"}


@pytest.mark.parametrize(
    "identity",
    [c for c in repair_checks.identities() if c.label != "rp-11.none"],
    ids=lambda c: c.label,
)
def test_repair_identity_holds(identity):
    v = verdict.judge(identity)
    assert v.verdict == "exact" or (identity.label in HEAVY and v.verdict == "numeric")
    # Rounding level: 1e-12 relative (observed ≤ 5e-16 over the 10⁴ sampled points).
    assert v.residual["max_relative"] < 1e-12


@pytest.mark.parametrize(
    "identity",
    [
        repair_checks.heterogeneous_no_forcing(),
        repair_checks.observer_with_correction(0, known_term=False),
        repair_checks.observer_with_correction(1, known_term=False),
        repair_checks.outer_rate_joint1(sign=1.0),
    ],
    ids=[
        "heterogeneous-no-forcing",
        "observer1-without-term",
        "observer2-without-term",
        "wrong-sign",
    ],
)
def test_wrong_repair_claim_fails(identity):
    v = verdict.judge(identity)
    assert v.verdict == "fails"
    # A gross gap, not rounding: the judge's relative residual is far above NUMERIC_TOL (1e-10).
    assert v.residual["max_relative"] > 1e-6


def test_committed_verdicts_hold_the_repair_labels():
    committed = {v["label"]: v["verdict"] for v in json.loads(verify.JSON_PATH.read_text())}
    for label in repair_checks.ORDER:
        assert committed[label] == ("fails" if label == "rp-11.none" else "exact"), label
