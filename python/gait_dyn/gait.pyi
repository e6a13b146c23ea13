"""Type stubs of gait_dyn.gait (the thesis's studies). Results are dicts of numpy arrays."""

from typing import Any, Dict, Iterable, List, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

from . import Model

Array = npt.NDArray[np.float64]
Result = Dict[str, Any]

SWEEP_PARAMETERS: Tuple[str, ...]

class StaticModel:
    body_mass: float
    gravity: float
    supported_weight_fraction: float
    d1: float
    d2: float
    d3: float
    d4: float
    def __init__(
        self,
        body_mass: float = 77.0,
        gravity: float = 9.81,
        supported_weight_fraction: float = ...,
        d1: float = 0.0439,
        d2: float = 0.0864,
        d3: float = 0.2636,
        d4: float = 0.539,
    ) -> None: ...

def static_crutch(
    load_fraction: npt.ArrayLike = 0.0,
    angle: npt.ArrayLike = 0.0,
    model: Optional[StaticModel] = None,
) -> Dict[str, Array]:
    """abductor_moment_nm_per_kg, abductor_moment_nm, abductor_force_n, moment_reduction."""
def full_compensation_load_fraction(
    angle: npt.ArrayLike = 0.0, model: Optional[StaticModel] = None
) -> Array: ...
def slip_limit(mu: float = 0.5) -> float: ...

class InverseStudy:
    """10-DOF inverse dynamics over single support (thesis §3.3, §4.2). Pickles."""

    def __init__(
        self,
        model: Optional[Model] = None,
        timing: str = "data",
        samples: int = 41,
        harmonics: int = 5,
        work_rule: str = "trapezoid",
    ) -> None: ...
    @property
    def model(self) -> Model: ...
    @property
    def body_mass(self) -> float: ...
    @property
    def body_weight(self) -> float: ...
    @property
    def single_support_s(self) -> float: ...
    def sample_times(self) -> Array: ...
    def kinematics_at(self, t: float) -> Result: ...
    def normal_gait_torques(self) -> Result: ...
    def crutch_force_needed(self, beta: float = 0.0) -> Result: ...
    def abductor_moment_with_crutch(
        self,
        fraction_bw: Optional[float] = None,
        *,
        newtons: Optional[float] = None,
        coefficient: Optional[float] = None,
        beta: float = 0.0,
    ) -> Result: ...
    def torques_at(self, t: float, cf: float = 0.0, beta: float = 0.0) -> Array: ...
    def report(self) -> Result: ...

def forward_run(**case: Any) -> Result: ...
def forward_runs(cases: Iterable[Dict[str, Any]]) -> List[Result]: ...
def sweep(parameter: str, values: Sequence[float], **common: Any) -> List[Result]: ...
