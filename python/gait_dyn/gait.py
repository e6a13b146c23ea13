"""The gait floor: the thesis's studies on the built-in gait skeleton.

- :func:`static_crutch` — the static planar crutch model (thesis eqs. 1.1, 1.2, 4.1; fig. 4.20).
- :class:`InverseStudy` — 10-DOF inverse dynamics over single support: joint torques, the
  crutch force needed with the stance hip abductors paralysed (fig. 4.18), the abductor moment
  with a crutch load (fig. 4.20 dots), work per step.
- :func:`forward_run`, :func:`forward_runs`, :func:`sweep` — 6-DOF forward dynamics of single
  support with weakness, torso tilt, hip hiking and crutch perturbations (thesis §4.1).

Every result is a dict of numpy arrays and plain numbers (it pickles, so it can come back from
a multiprocessing or Dask worker). Angles in rad, forces in N, moments in N·m (or N·m/kg where
the key says so), times in s.
"""

from __future__ import annotations

from typing import Any, Dict, Iterable, List, Optional, Sequence

import numpy as np

from . import _native
from ._native import InverseStudy

__all__ = [
    "StaticModel",
    "static_crutch",
    "slip_limit",
    "full_compensation_load_fraction",
    "InverseStudy",
    "forward_run",
    "forward_runs",
    "sweep",
    "SWEEP_PARAMETERS",
]


class StaticModel:
    """Parameters of the static planar model (fig. 4.19), distances in m in the frontal plane
    from the stance hip centre O. The defaults are the thesis's (from Neumann): 77 kg,
    g = 9.81 m/s², 5/6 of body weight supported above the hip, D1 = 4.39 cm (abductor moment
    arm), D2 = 8.64 cm (hip to the supported weight's line), D3 = 26.36 cm (that line to the
    crutch point), D4 = 53.9 cm (height of the crutch point)."""

    def __init__(
        self,
        body_mass: float = 77.0,
        gravity: float = 9.81,
        supported_weight_fraction: float = 5.0 / 6.0,
        d1: float = 0.0439,
        d2: float = 0.0864,
        d3: float = 0.2636,
        d4: float = 0.539,
    ) -> None:
        self.body_mass = float(body_mass)
        self.gravity = float(gravity)
        self.supported_weight_fraction = float(supported_weight_fraction)
        self.d1, self.d2, self.d3, self.d4 = float(d1), float(d2), float(d3), float(d4)

    def _params(self) -> List[float]:
        return [
            self.body_mass,
            self.gravity,
            self.supported_weight_fraction,
            self.d1,
            self.d2,
            self.d3,
            self.d4,
        ]

    def __repr__(self) -> str:
        return (
            f"StaticModel(body_mass={self.body_mass}, gravity={self.gravity}, "
            f"supported_weight_fraction={self.supported_weight_fraction}, d1={self.d1}, "
            f"d2={self.d2}, d3={self.d3}, d4={self.d4})"
        )


def static_crutch(
    load_fraction: Any = 0.0, angle: Any = 0.0, model: Optional[StaticModel] = None
) -> Dict[str, np.ndarray]:
    """The static planar crutch model: the hip abductor moment that holds the pelvis level in
    single-leg stance with a contralateral crutch (thesis eq. 4.1; eqs. 1.1, 1.2 without a
    crutch or with a vertical one).

    ``load_fraction`` (crutch force as a fraction of body weight, 0..1) and ``angle`` (rad from
    vertical, |β| < π/2) broadcast against each other like numpy arrays. Returns a dict of
    arrays of the broadcast shape:

    - ``abductor_moment_nm_per_kg`` (N·m/kg), ``abductor_moment_nm`` (N·m),
    - ``abductor_force_n`` (N, moment / D1),
    - ``moment_reduction`` (fraction of the no-crutch moment removed by the crutch),
    - ``load_fraction``, ``angle`` (the broadcast inputs).

    >>> static_crutch()["abductor_moment_nm_per_kg"]   # thesis: 0.71 N·m/kg
    """
    model = model or StaticModel()
    f, b = np.broadcast_arrays(np.asarray(load_fraction, float), np.asarray(angle, float))
    m_kg, m, force, red = _native._static_crutch(
        f.ravel().tolist(), b.ravel().tolist(), model._params()
    )
    shape = f.shape
    return {
        "abductor_moment_nm_per_kg": m_kg.reshape(shape),
        "abductor_moment_nm": m.reshape(shape),
        "abductor_force_n": force.reshape(shape),
        "moment_reduction": red.reshape(shape),
        "load_fraction": np.array(f),
        "angle": np.array(b),
    }


def full_compensation_load_fraction(angle: Any = 0.0, model: Optional[StaticModel] = None) -> np.ndarray:
    """The crutch load (fraction of body weight) at which the static abductor moment is zero,
    per crutch angle (rad); same shape as ``angle``."""
    model = model or StaticModel()
    b = np.asarray(angle, float)
    out = _native._static_full_compensation(b.ravel().tolist(), model._params())
    return np.asarray(out).reshape(b.shape)


def slip_limit(mu: float = 0.5) -> float:
    """The largest crutch angle from vertical before the tip slips, rad: atan(μ) (thesis
    §4.2.1: μ = 0.5 gives 0.46 rad)."""
    return _native._slip_limit(float(mu))


def forward_runs(cases: Iterable[Dict[str, Any]]) -> List[Dict[str, Any]]:
    """Runs several forward cases (see :func:`forward_run` for the keys), in parallel in Rust
    with the GIL released; returns one result dict per case, in order."""
    return _native._forward_runs([dict(c) for c in cases])


def forward_run(**case: Any) -> Dict[str, Any]:
    """One 6-DOF forward-dynamics run of single support (thesis §4.1) on the thesis skeleton.

    Keys (all optional):

    - ``label`` (str); ``abductor_strength`` (factor on the stance hip abductor torque, 1 =
      normal, 0 = paralysed); ``strength`` ({joint: factor} for any joint);
    - ``torso_tilt`` (rad, over the stance leg); ``initial_obliquity`` (rad added to ψ3(0),
      hip hiking); ``crutch_load`` (fraction of body weight, None = no crutch) and
      ``crutch_angle`` (rad from vertical);
    - ``torque_mode``: "normal_gait_moments" (the thesis: measured moments) or
      "inverse_dynamics" (this model's own ID along normal gait); ``timing``: "subject" or
      "thesis"; ``quirks``: "corrected" or "thesis_code";
    - ``rtol``, ``atol``, ``max_step`` (s); ``stop_at_toe_strike`` (bool);
      ``pelvis_min_height`` (m or None); ``early_window`` (s); ``sample_dt`` (s);
      ``horizon`` (s or None).

    Returns a dict: ``t`` (n,), ``z``/``zd``/``z_ref`` (n, 6) over ``coordinate_names``
    (φ1, φ2, θ3, ψ3, φ4, φ5, rad and rad/s), ``q``/``qd``/``tau``/``tau_base`` (n, 12) over
    ``joint_names``, ``pelvis``/``toe`` (n, 3) m, ``pelvis_height``, ``toe_height``, clearances
    (n,), ``stop`` (why it ended), ``t_end``, ``toe_strike_t``, ``metrics`` and ``early``
    (dicts: ranges of obliquity and rotation, step length, work J, energy cost J/kg/m, ...),
    ``integrator`` (counters).
    """
    return forward_runs([case])[0]


SWEEP_PARAMETERS = (
    "abductor_strength",
    "torso_tilt",
    "initial_obliquity",
    "crutch_load",
    "crutch_angle",
)


def sweep(parameter: str, values: Sequence[float], **common: Any) -> List[Dict[str, Any]]:
    """Forward runs over values of one parameter (one of :data:`SWEEP_PARAMETERS`), the other
    keys of :func:`forward_run` in ``common``. E.g. the abductor sweep of fig. 4.3:
    ``sweep("abductor_strength", np.linspace(0, 1, 11))``; the crutch angle study:
    ``sweep("crutch_angle", [0, 0.2, 0.4], crutch_load=0.15, abductor_strength=0)``."""
    if parameter not in SWEEP_PARAMETERS:
        raise _native_input_error(
            f"sweep parameter must be one of {', '.join(SWEEP_PARAMETERS)}, not {parameter!r}"
        )
    cases = []
    for v in values:
        c = dict(common)
        c[parameter] = float(v)
        c.setdefault("label", f"{parameter}={float(v):g}")
        cases.append(c)
    return forward_runs(cases)


def _native_input_error(message: str) -> Exception:
    from ._errors import InputError

    return InputError(message)
