"""Arms from URDF: the CasADi model against Newton–Euler, the classification of every example
arm in examples/arms/, and the refusals of bad input (exit 2 naming the element)."""

import functools
import subprocess
import sys
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from elsync_symbolic import classify, model, newton_euler, rigid_body, urdf_chain

ROOT = Path(__file__).resolve().parents[2]
ARMS = ROOT / "examples" / "arms"
#: Whether the paper's method applies to each committed example arm (the closing remark).
EXPECTED = {
    "planar_2r": True,
    "scara": True,
    "elbow": True,
    "cylindrical": True,
    "planar_3r": False,
    "planar_rrp": False,
}
#: The issue's bound for relative agreement of two double-precision computations of the same
#: quantity; both sides here round at ~1e-15 relative, so 1e-10 leaves margin yet catches any
#: wrong term (which moves the result by O(1) of its size).
TOL = 1e-10


@functools.cache
def _classified(name: str) -> classify.Classification:
    return classify.classify(ARMS / f"{name}.urdf")


def test_every_example_arm_has_an_expected_verdict():
    assert {p.stem for p in ARMS.glob("*.urdf")} == set(EXPECTED)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_lagrangian_model_matches_newton_euler(name):
    chain = urdf_chain.read(ARMS / f"{name}.urdf")
    arm = rigid_body.build(chain)
    qdd = ca.SX.sym("qdd", arm.n)
    tau = ca.Function(
        "tau", [arm.q, arm.qd, qdd, arm.params, arm.g], [arm.M @ qdd + arm.C @ arm.qd + arm.G]
    )
    rng = np.random.default_rng(7)
    for _ in range(100):
        q, qd, a = (rng.uniform(-3, 3, arm.n) for _ in range(3))
        params = arm.values * rng.uniform(0.5, 2.0, arm.values.size)  # other inertial values
        g = rng.uniform(1, 20)
        ours = np.array(tau(q, qd, a, params, g)).ravel()
        theirs = newton_euler.inverse_dynamics(chain, params, q, qd, a, g)
        assert np.max(np.abs(ours - theirs)) <= TOL * np.max(np.abs(theirs))


def test_planar_2r_urdf_is_the_papers_robot():
    result = _classified("planar_2r")
    paper = np.array(model.o_from_physical(ca.DM(model.PAPER_PHYSICAL))).ravel()
    assert result.extra["paper_form"]["holds"]
    np.testing.assert_allclose(result.extra["paper_form"]["O"], paper, rtol=1e-12)
    # sup δ of the paper's robot (verdict equ-002: 33.3)
    assert abs(result.extra["delta"]["sup_abs"] - 33.345) < 1e-3


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_classify_example_arm(name):
    result = _classified(name)
    assert 1 in result.cyclic
    assert result.applies == EXPECTED[name], result.summary
    if result.applies:
        assert result.spot_check["max_relative"] <= TOL
        assert all(classify.holds(v) for v in result.verdicts if not v.label.startswith("cyc"))
    else:
        assert result.obstruction is not None and abs(result.obstruction["W_there"]) > 0


def test_spot_check_catches_a_wrong_structure():
    result = _classified("planar_2r")
    wrong_f = result.f * 1.01  # δ off by 1 %
    spot = classify.spot_check(result.symbols, result.T, wrong_f, result.D)
    assert spot["max_relative"] > 1e-4


def test_elbow_arm_nests_the_papers_transform():
    result = _classified("elbow")
    rows = [["M11", "M12", "M13"], ["0", "h22", "h23"], ["0", "0", "sqrt(|h|/h22)"]]
    assert result.T_text == rows


def _run(path: Path):
    return subprocess.run(
        [sys.executable, "-m", "elsync_symbolic", "classify", str(path)],
        capture_output=True,
        text=True,
        env={"PYTHONPATH": str(ROOT / "symbolic")},
        check=False,
    )


def _variant(tmp_path, name, old, new, count=1):
    text = (ARMS / "planar_2r.urdf").read_text()
    assert old in text
    path = tmp_path / f"{name}.urdf"
    path.write_text(text.replace(old, new, count))
    return path


@pytest.mark.parametrize(
    ("name", "old", "new", "message"),
    [
        ("not_xml", "</robot>", "</robo>", "not_xml.urdf:"),
        ("unknown_type", 'type="revolute"', 'type="floating"', "joint 'shoulder': joint type"),
        ("bad_type", 'type="revolute"', 'type="screw"', "joint[@name='shoulder']"),
        ("branch", '<parent link="link1"/>', '<parent link="base"/>', "not a serial chain"),
        ("no_inertial", '<mass value="0.5"/>', "", "link[@name='link1']/inertial"),
    ],
)
def test_bad_urdf_exits_2_naming_the_element(tmp_path, name, old, new, message):
    run = _run(_variant(tmp_path, name, old, new))
    assert run.returncode == 2, run.stderr
    assert message in run.stderr and run.stdout == ""


def test_moving_link_without_inertial_exits_2(tmp_path):
    text = (ARMS / "planar_2r.urdf").read_text()
    start, end = text.index("<inertial>"), text.index("</inertial>") + len("</inertial>")
    path = tmp_path / "massless.urdf"
    path.write_text(text[:start] + text[end:])
    run = _run(path)
    assert run.returncode == 2
    assert "massless.urdf:5: link 'link1': moving link without <inertial>" in run.stderr


def test_missing_file_exits_2(tmp_path):
    run = _run(tmp_path / "none.urdf")
    assert run.returncode == 2 and "cannot read" in run.stderr


def test_one_joint_arm_and_four_joint_arm(tmp_path):
    text = (ARMS / "planar_3r.urdf").read_text()
    one = (
        text[: text.index('  <link name="link2">')] + text[text.index('  <joint name="shoulder"') :]
    )
    one = one[: one.index('  <joint name="elbow"')] + "</robot>\n"
    (tmp_path / "one.urdf").write_text(one)
    single = classify.classify(tmp_path / "one.urdf")
    assert single.applies and single.T_text == [["M11"]]
    assert single.spot_check["max_relative"] <= TOL
    four = text.replace(
        "</robot>",
        '  <link name="link4"><inertial><mass value="0.1"/>'
        '<inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>\n'
        '  <joint name="j4" type="revolute"><parent link="link3"/><child link="link4"/>'
        '<origin xyz="0.2 0 0"/><axis xyz="0 -1 0"/>'
        '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint>\n</robot>',
    )
    (tmp_path / "four.urdf").write_text(four)
    result = classify.classify(tmp_path / "four.urdf")
    assert not result.applies and "n ≤ 3" in result.summary


def test_an_external_entity_is_not_read(tmp_path):
    path = tmp_path / "xxe.urdf"
    secret = tmp_path / "secret.txt"
    secret.write_text("do-not-read")
    path.write_text(
        f'<?xml version="1.0"?>\n<!DOCTYPE robot [<!ENTITY s SYSTEM "file://{secret}">]>\n'
        '<robot name="&s;"><link name="base"/></robot>\n'
    )
    run = _run(path)
    assert run.returncode == 2 and "external entity" in run.stderr
    assert "do-not-read" not in run.stderr + run.stdout
