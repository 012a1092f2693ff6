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

from . import model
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


def _inputs(spec: Spec, rng: np.random.Generator, k: int) -> list[list[float]]:
    phys = list(model.PAPER_PHYSICAL) if k < N_PAPER else _physical(rng)
    o, g = o_and_g(phys)
    inputs = []
    for name in spec.inputs:
        if name == "phys":
            inputs.append(phys)
        elif name == "o":
            inputs.append(o)
        elif name == "g":
            inputs.append([g])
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
    for k in range(N_CASES):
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
