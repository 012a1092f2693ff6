"""Type stubs of the native module `elsync._elsync` (private: the package `elsync` wraps it
and documents it; tests/test_bindings_api.py checks these names against the module)."""

from typing import Any

from . import model as model

GRAPH_DICT_SOURCE: str
SCENARIO_DICT_SOURCE: str

class InputError(ValueError): ...
class InternalError(RuntimeError): ...

class Run:
    @property
    def summary(self) -> dict[str, Any]: ...
    def arrays(self) -> dict[str, Any]: ...
    def to_csv(self) -> str: ...

class Prepared:
    def __init__(self, scenario: Any = None) -> None: ...
    def vary(self, changes: dict[str, Any]) -> Prepared: ...
    @property
    def scenario(self) -> dict[str, Any]: ...
    @property
    def ids(self) -> list[str]: ...
    def run(self) -> Run: ...

def gains(
    graph: Any = None,
    *,
    kappa: Any = None,
    kc1: float | None = None,
    kc2: float | None = None,
    kc3: float | None = None,
    ko1: float | None = None,
    ko2: float | None = None,
    zbar0: float | None = None,
    p: str = "both",
    gap: float | None = None,
    max_seconds: float | None = None,
) -> dict[str, Any]: ...
def sweep_size(text: str, source: str) -> int: ...
def sweep_spec_text(spec: Any) -> tuple[str, str]: ...
def sweep_table(
    text: str, source: str, start: int | None = None, stop: int | None = None
) -> dict[str, Any]: ...
