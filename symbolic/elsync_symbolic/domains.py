"""Sampling domains for the verifier's numeric checks (all ranges in SI units).

Robots: the first `PAPER_POINTS` points use the paper's robot (`model.PAPER_PHYSICAL`); the
others are random physical robots with m_i ∈ [0.1, 10] kg, l_i ∈ [0.1, 2] m,
lc_i = l_i·U[0.05, 1], J_i = m_i l_i²·U[0.001, 0.3], g ∈ [1, 25] m/s².
"""

# ruff: noqa: E741 - `O` is the paper's name for the inertial parameter vector.
from collections.abc import Callable

import casadi as ca
import numpy as np

from . import model
from .verdict import Domain, Variable

PAPER_POINTS = 1000
ROBOT_TEXT = (
    f"robots (the paper's for {PAPER_POINTS} points; else m_i ∈ [0.1, 10], l_i ∈ [0.1, 2], "
    "lc_i/l_i ∈ [0.05, 1], J_i/(m_i l_i²) ∈ [0.001, 0.3], g ∈ [1, 25])"
)

Sampler = Callable[[np.random.Generator, int], np.ndarray]


def physical(rng: np.random.Generator, n: int) -> np.ndarray:
    """(9, n) physical parameters, ordered as `model.PHYSICAL_NAMES`."""
    m = rng.uniform(0.1, 10.0, (2, n))
    length = rng.uniform(0.1, 2.0, (2, n))
    lc = length * rng.uniform(0.05, 1.0, (2, n))
    inertia = m * length**2 * rng.uniform(0.001, 0.3, (2, n))
    g = rng.uniform(1.0, 25.0, (1, n))
    phys = np.vstack([m[0], m[1], length[0], length[1], lc[0], lc[1], inertia, g])
    phys[:, : min(n, PAPER_POINTS)] = np.array(model.PAPER_PHYSICAL)[:, None]
    return phys


def _o_of_phys() -> ca.Function:
    phys = ca.SX.sym("phys", 9)
    return ca.Function("O", [phys], [model.o_from_physical(phys)])


def inertial(rng: np.random.Generator, n: int) -> np.ndarray:
    """(5, n) O = [O1..O5] of `physical` robots."""
    return np.array(_o_of_phys().map(n)(physical(rng, n)))


def uniform(low: float, high: float, size: int) -> Sampler:
    return lambda rng, n: rng.uniform(low, high, (size, n))


def names(prefix: str, size: int, first: int = 1) -> tuple[str, ...]:
    return tuple(f"{prefix}{k}" for k in range(first, first + size))


def domain(blocks: list[tuple[Variable, Sampler, str]]) -> Domain:
    """A domain from (variable, sampler, description) blocks, sampled in the given order."""
    return Domain(
        variables=tuple(v for v, _, _ in blocks),
        draw=lambda rng, n: [sample(rng, n) for _, sample, _ in blocks],
        text="; ".join(text for _, _, text in blocks if text),
    )


def o_block(O: ca.SX) -> tuple[Variable, Sampler, str]:
    return Variable(O, names("O", 5), positive=True), inertial, f"O from {ROBOT_TEXT}"


def phys_block(phys: ca.SX) -> tuple[Variable, Sampler, str]:
    return Variable(phys, model.PHYSICAL_NAMES, positive=True), physical, ROBOT_TEXT


def box(sx: ca.SX, label: tuple[str, ...], low: float, high: float, text: str, positive=False):
    """A block sampled uniformly in [low, high] per component; `text` names it, e.g. 'q'."""
    size = sx.numel()
    return (
        Variable(sx, label, positive=positive),
        uniform(low, high, size),
        f"{text} ∈ [{_number(low)}, {_number(high)}]" + ("" if size == 1 else f"^{size}"),
    )


def _number(x: float) -> str:
    return {np.pi: "π", -np.pi: "−π"}.get(x, f"{x:g}")
