"""Golden vectors: seeded inputs and CasADi's outputs for every emitted function.

Each case also carries, per output entry, the *scale of its terms*: the first-order
rounding-error bound of `error_bound` in units of ε (≥ |value|; the sizes of the terms the
entry is computed from, weighted by its sensitivity to them). The Rust test measures the
error of an entry relative to max(|expected|, scale), because the rounding error of a
computation is proportional to its terms, not to the (possibly cancelled) result.
"""

import functools
import json
import math
import zlib

import casadi as ca
import numpy as np

from . import follower, model
from .emit_functions import INPUT_LEN, Spec, function
from .error_bound import evaluate
from .sx_walk import walk

SEED = 20261212
N_CASES = 240
N_PAPER = 40  # the first cases use the paper's robot, the rest a fresh random robot each
EXTREME_ANGLE = 1e3  # rad

#: Sampling range of each non-parameter input (uniform), by name.
RANGES = {"qd": 10.0, "qdd": 50.0, "tau": 20.0, "z": 10.0}


def _physical(rng: np.random.Generator) -> list[float]:
    """A random physical two-link robot (SI units): masses 0.1..5 kg, lengths 0.1..2 m,
    centres of mass inside the links, link inertias 1..50 % of m l²; gravity 1..25 m/s²."""
    m = rng.uniform(0.1, 5.0, 2)
    length = rng.uniform(0.1, 2.0, 2)
    lc = length * rng.uniform(0.05, 0.95, 2)
    j = m * length**2 * rng.uniform(0.01, 0.5, 2)
    phys = [m[0], m[1], length[0], length[1], lc[0], lc[1], j[0], j[1], rng.uniform(1.0, 25.0)]
    return [float(x) for x in phys]


@functools.cache
def _o_function() -> ca.Function:
    p = ca.SX.sym("p", 9)
    return ca.Function("o", [p], [model.o_from_physical(p)])


def o_and_g(phys: list[float]) -> tuple[list[float], float]:
    """O = [O1..O5] and g of a physical parameter vector, checked positive definite."""
    o = [float(x) for x in np.asarray(_o_function()(phys)).ravel()]
    if not (o[2] > 0 and o[2] * (o[0] - o[2]) > o[1] ** 2):
        raise ValueError(f"robot {phys} gives an indefinite M for some q2")
    return o, float(phys[8])


def _angle(rng: np.random.Generator, k: int) -> float:
    """Ordinary angles for most cases, extreme ones (exactly ±1e3 rad, or up to it) for
    every fifth and every seventh case."""
    if k % 5 == 0:
        return float(rng.choice([-EXTREME_ANGLE, EXTREME_ANGLE]))
    if k % 7 == 0:
        return float(rng.uniform(-EXTREME_ANGLE, EXTREME_ANGLE))
    return float(rng.uniform(-math.pi, math.pi))


def _follower_input(name: str, rng: np.random.Generator, k: int) -> list[float] | None:
    """A closed-loop input (`follower.INPUT_LEN`), or None for a model input: gains in
    0.5..50 with κ in 1..5; sw(s) in −1..1 and sw′(s) log-uniform in 0.01..300; γ and c
    log-uniform so that both sides of the correction's clamp are reached; γ = 0 (the paper's
    design) every sixth case and no saturation (c = f64::MAX) every fourth."""
    log = lambda lo, hi: float(10.0 ** rng.uniform(lo, hi))  # noqa: E731
    if name == "y":
        return [_angle(rng, k), _angle(rng, k + 1), *(float(x) for x in rng.uniform(-10, 10, 7))]
    if name == "gains":
        return [*(float(x) for x in rng.uniform(0.5, 50.0, 5)), float(rng.uniform(1.0, 5.0))]
    if name == "corr":
        gamma = 0.0 if k % 6 == 0 else log(-2.0, 0.5)
        return [gamma, float(np.finfo(float).max) if k % 4 == 0 else log(-1.0, 2.5)]
    if name == "dsw":
        return [log(-2.0, 2.5), log(-2.0, 2.5)]
    if name == "weight":
        return [float(rng.uniform(0.5, 4.0))]
    if name == "beta":
        return [0.0 if k % 3 == 0 else log(-2.0, 0.5)]
    ranges = {"w": 3.0, "x2": 10.0, "recv": 40.0, "sigma": 2.0, "ff": 20.0, "sw": 1.0}
    if name in ranges:
        n = {**follower.INPUT_LEN, **follower.TRACKING_INPUT_LEN}[name]
        return [float(x) for x in rng.uniform(-ranges[name], ranges[name], n)]
    return None


def _inputs(spec: Spec, rng: np.random.Generator, k: int) -> list[list[float]]:
    phys = list(model.PAPER_PHYSICAL) if k < N_PAPER else _physical(rng)
    o, g = o_and_g(phys)
    plant_o, plant_g = o, g
    if "plant_o" in spec.inputs and k % 4 != 1:
        # A model error: the arm's parameters 0.9–1.1 of the controller's (every fourth case exact).
        plant_o, plant_g = o_and_g([p * float(rng.uniform(0.9, 1.1)) for p in phys])
    inputs = []
    for name in spec.inputs:
        loop_input = _follower_input(name, rng, k)
        if loop_input is not None:
            inputs.append(loop_input)
        elif name == "phys":
            inputs.append(phys)
        elif name == "o":
            inputs.append(o)
        elif name == "g":
            inputs.append([g])
        elif name == "plant_o":
            inputs.append(plant_o)
        elif name == "plant_g":
            inputs.append([plant_g])
        elif name in ("q2", "q"):
            inputs.append([_angle(rng, k + j) for j in range(INPUT_LEN[name])])
        else:
            r = RANGES[name]
            inputs.append([float(x) for x in rng.uniform(-r, r, INPUT_LEN[name])])
    return inputs


def cases(spec: Spec) -> list[dict]:
    """The golden cases of one function: inputs, CasADi's output, and term scales."""
    f = function(spec)
    program = walk(f)
    rng = np.random.default_rng([SEED, zlib.crc32(spec.name.encode())])
    result = []
    for k in range(N_CASES if spec.cases is None else spec.cases):
        inputs = _inputs(spec, rng, k)
        expected = [float(x) for x in np.asarray(f(*inputs)).ravel(order="F")]
        approx, scale = evaluate(program, inputs)
        if not np.allclose(approx, expected, rtol=1e-9, atol=1e-9 * max(scale)):
            raise RuntimeError(f"{spec.name}: walked program disagrees with CasADi at {inputs}")
        result.append({"in": inputs, "out": expected, "scale": scale})
    return result


def vectors(spec: Spec) -> str:
    """The golden file of `spec` as JSON text, one case per line (floats round-trip)."""
    head = {"function": spec.name, "inputs": list(spec.inputs), "seed": SEED}
    lines = [json.dumps(c, separators=(",", ":")) for c in cases(spec)]
    body = ",\n".join(lines)
    return f'{json.dumps(head)[:-1]}, "cases": [\n{body}\n]}}\n'


#: `emit --check` accepts golden outputs that differ from a fresh emission by this much
#: relative to max(|value|, scale): CasADi's outputs come from the platform libm, whose
#: last bit may differ between versions (≤ a few ulp ≈ 1e-15 of the result's terms).
OUT_TOLERANCE = 1e-15
#: ... and scales that differ by this much relative: numpy (which computes them) may pick
#: other SIMD kernels on another CPU; a scale is a bound, needed to a few digits only.
SCALE_TOLERANCE = 1e-9


def same_vectors(committed: str, fresh: str) -> bool:
    """Whether a committed golden file matches a fresh emission: identical text, or the same
    functions, seeds and inputs with outputs and scales equal up to the platform tolerances
    above (so a stale or hand-edited file is caught, another libm is not)."""
    if committed == fresh:
        return True
    try:
        old, new = json.loads(committed), json.loads(fresh)
    except json.JSONDecodeError:
        return False
    head = ("function", "inputs", "seed")
    if [old.get(k) for k in head] != [new[k] for k in head]:
        return False
    if not isinstance(old.get("cases"), list) or len(old["cases"]) != len(new["cases"]):
        return False
    return all(_same_case(a, b) for a, b in zip(old["cases"], new["cases"], strict=True))


def _same_case(old: dict, new: dict) -> bool:
    if old.get("in") != new["in"] or len(old.get("out", [])) != len(new["out"]):
        return False
    if len(old.get("scale", [])) != len(new["scale"]):
        return False
    for a, b, sa, sb in zip(old["out"], new["out"], old["scale"], new["scale"], strict=True):
        if abs(a - b) > OUT_TOLERANCE * max(abs(b), sb) or abs(sa - sb) > SCALE_TOLERANCE * sb:
            return False
    return True
