"""`elsync.Gains`: the gains Theorem 1 guarantees for a graph, with numpy matrices."""

from dataclasses import dataclass
from html import escape
from typing import Any

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]


def _array(value: Any) -> Array | None:
    return None if value is None else np.asarray(value, dtype=np.float64)


@dataclass(frozen=True)
class Certificate:
    """The optimal P's search result: ``value`` ≤ the true optimum ≤ ``bound``.

    Attributes
    ----------
    value : float
        λ_min(Q)/λ_max(P) at the P found.
    bound : float
        A certified upper bound of the optimum.
    gap : float
        (bound − value)/value.
    stop : str
        Why the search stopped (``"gap"``, ``"time"``, ...).
    method : str
        The search method (``"interior_point"`` or ``"lbfgs"``).
    """

    value: float
    bound: float
    gap: float
    stop: str
    method: str


@dataclass(frozen=True)
class PAssessment:
    """Theorem 1's check with one diagonal P.

    Attributes
    ----------
    choice : str
        ``"lemma2"`` (P = diag(1/h_i)), ``"corrected"`` (diag(y_i/h_i)) or ``"optimal"``.
    p : ndarray, shape (N,)
        The diagonal of P.
    kc2_bound : float
        The k_c2 that (eq_r2_them) needs with this P, at the scenario's κ.
    kc2_margin : float
        k_c2 − kc2_bound: ≥ 0 when the gain suffices.
    lambda_min_q : float
        λ_min(Q), Q = P(L+B) + (L+B)ᵀP.
    q_spectrum : ndarray, shape (N,)
        The eigenvalues of Q.
    theorem_satisfied : bool
        Whether every condition of Theorem 1 holds with this P.
    certificate : Certificate or None
        For the optimal P, its search's certificate; else None.
    """

    choice: str
    p: Array
    kc2_bound: float | None
    kc2_margin: float | None
    lambda_min_q: float
    q_spectrum: Array | None
    theorem_satisfied: bool
    certificate: Certificate | None

    @classmethod
    def of(cls, block: dict[str, Any]) -> "PAssessment":
        solve = (block.get("sdp") or {}).get("solve")
        certificate = None
        if solve is not None:
            fields = ("value", "bound", "gap", "stop", "method")
            certificate = Certificate(**{k: solve[k] for k in fields})
        return cls(
            choice=block["choice"],
            p=np.asarray(block["p"], dtype=np.float64),
            kc2_bound=block["kc2_bound"],
            kc2_margin=block["kc2_margin"],
            lambda_min_q=block["lambda_min_q"],
            q_spectrum=_array(block["q_spectrum"]),
            theorem_satisfied=block["theorem_satisfied"],
            certificate=certificate,
        )


class Gains:
    """The gain report of a communication graph, as ``elsync gains --json`` prints it.

    Attributes
    ----------
    leader : str
        The leader's id.
    followers : list of str
        The follower ids (the order of every matrix).
    laplacian, l_plus_b : ndarray, shape (N, N), or None
        L and L + B (None above the report's matrix size limit).
    pinning : ndarray, shape (N,), or None
        The diagonal of B.
    h : ndarray, shape (N,)
        H = (L + B)⁻¹ 1.
    sigma_max : float
        σ̄(L + B).
    kappa : float
        The κ assessed (κ* when it was "auto").
    gains : dict of str to float
        The gains assessed: ``ko1, ko2, kc1, kc2, kc3, kappa``.
    zbar0 : float
        z̄₀ = sup ‖ż₀‖ of Assumption 1.
    p : dict of str to PAssessment
        Theorem 1's check per P asked for, by its choice (``g.p["optimal"].kc2_bound``).
    repair : dict
        The repaired design's proposal for this graph (γ, μ, β, λ(L+B) bounds).

    See Also
    --------
    gains : what makes one.

    Examples
    --------
    >>> import elsync
    >>> g = elsync.gains(kc2=40)
    >>> g.l_plus_b.shape
    (4, 4)
    >>> round(g.p["optimal"].kc2_bound, 2), g.p["optimal"].theorem_satisfied
    (27.98, True)
    """

    def __init__(self, report: dict[str, Any]) -> None:
        self._report = report
        graph, matrices = report["graph"], report["matrices"] or {}
        self.leader: str = graph["leader"]
        self.followers: list[str] = graph["followers"]
        self.laplacian = _array(matrices.get("laplacian"))
        self.pinning = _array(matrices.get("pinning"))
        self.l_plus_b = _array(matrices.get("l_plus_b"))
        self.h: Array = np.asarray(report["h"], dtype=np.float64)
        self.sigma_max: float = report["sigma_max"]
        self.kappa: float = report["kappa"]["value"]
        self.gains: dict[str, float] = report["gains"]
        self.zbar0: float = report["zbar0"]
        self.p = {block["choice"]: PAssessment.of(block) for block in report["p"]}
        self.repair: dict[str, Any] = report["repair"]

    def to_dict(self) -> dict[str, Any]:
        """The report as the dict of ``elsync gains --json`` (schema "elsync-gains/2").

        Returns
        -------
        dict
        """
        return self._report

    def _rows(self) -> list[list[str]]:
        def number(x: float | None) -> str:
            return "—" if x is None else f"{x:.4g}"

        rows = []
        for a in self.p.values():
            gap = "—" if a.certificate is None else f"{a.certificate.gap:.1e}"
            verdict = "holds" if a.theorem_satisfied else "fails"
            row = [a.choice, number(a.kc2_bound), number(a.kc2_margin)]
            rows.append([*row, f"{a.lambda_min_q:.4g}", gap, verdict])
        return rows

    _HEAD = ("P", "k_c2 bound", "k_c2 margin", "λ_min(Q)", "certified gap", "Theorem 1")

    def _title(self) -> str:
        return (
            f"Gains for {len(self.followers)} followers (leader {self.leader}), "
            f"k_c2 = {self.gains['kc2']:g}, κ = {self.kappa:.4g}"
        )

    def _repr_html_(self) -> str:
        head = "".join(f"<th>{escape(h)}</th>" for h in self._HEAD)
        body = "".join(
            "<tr>" + "".join(f"<td>{escape(c)}</td>" for c in row) + "</tr>" for row in self._rows()
        )
        return f"<p>{escape(self._title())}</p><table><tr>{head}</tr>{body}</table>"

    def __repr__(self) -> str:
        lines = [self._title(), "  " + " | ".join(self._HEAD)]
        lines += ["  " + " | ".join(row) for row in self._rows()]
        return "\n".join(lines)
