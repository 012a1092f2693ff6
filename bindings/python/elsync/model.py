"""The paper's two-link manipulator model, evaluated by the Rust code generated from CasADi
(toolkit/src/model/generated.rs), vectorised over numpy arrays of points.

Every function takes array-likes that broadcast in their leading dimensions: a scalar
argument (q2, g) of shape `lead`, a vector argument of shape `(*lead, n)` (q, qd, qdd, tau,
z: n = 2; O = [O1..O5]: n = 5; phys: n = 9). Results are float64 arrays of shape `lead`
(scalars; 0-d for a single point), `(*lead, n)` (vectors) or `(*lead, r, c)` (matrices,
with `M[..., i, j]` = M_ij: `mass_matrix(q2, O)[..., 0, 1]` is M12 = O3 + O2 cos q2).
Parameters are checked first (finite entries, M(q) positive definite for every O row,
g > 0, physical robots for phys), raising `elsync.InputError` with the offending index.

The paper's symbols are aliases: `M`, `G`, `T`, `A`, `D`, `f`. Functions, aliases and the
stubs (model.pyi) all come from symbolic/elsync_symbolic/emit_functions.py (`emit`).
"""

from ._elsync import model as _native

#: The generated functions, by their Rust names (toolkit/src/model/generated.rs).
GENERATED: tuple[str, ...] = tuple(_native.__all__)
globals().update({name: getattr(_native, name) for name in GENERATED})
globals().update({symbol: getattr(_native, name) for symbol, name in _native.SYMBOLS})

__all__ = [*GENERATED, "GENERATED", *(symbol for symbol, _ in _native.SYMBOLS)]
