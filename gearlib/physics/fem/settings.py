"""Settings of the finite-element crack model (config section ``fem``) and the error its stages raise."""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

from gearlib.core.parameters import ParameterError, check_integer, check_range


class FEMError(RuntimeError):
    """A stage of the finite-element computation (meshing, solution, contact) failed."""


@dataclass(frozen=True)
class FEMSettings:
    """Mesh and solver settings of the finite-element crack model (config section ``fem``).

    Attributes
    ----------
    teeth_each_side : int
        Healthy teeth on each side of the cracked tooth in the sector [-].
    size_far_m : float
        Element size far from the flank and the crack [m].
    size_flank_m : float
        Element size on the loaded flank of the cracked tooth (resolves the load patch) [m].
    size_crack_m : float
        Element size along the crack faces [m].
    size_crack_tip_m : float
        Element size at the crack tip [m].
    crack_face_friction : float or "stuck"
        Coulomb coefficient mu of the crack faces [-]; 0 frictionless; "stuck": faces that
        open freely but never slip where closed (infinite friction, `stuck_contact_forces`).
    path_samples : int
        Load positions spread evenly over the path of contact [-].
    mouth_samples : int
        Extra load positions within ``mouth_window_m`` of the pitch point, where the patch
        crosses the crack mouth [-].
    mouth_window_m : float
        Half-width of that window along the path [m].
    contact_iterations : int
        Largest number of fixed-point iterations of the friction problem [-].
    """

    teeth_each_side: int
    size_far_m: float
    size_flank_m: float
    size_crack_m: float
    size_crack_tip_m: float
    crack_face_friction: float | str
    path_samples: int
    mouth_samples: int
    mouth_window_m: float
    contact_iterations: int

    def __post_init__(self) -> None:
        check_integer("fem.teeth_each_side", self.teeth_each_side, 1, 4)
        for name in ("size_far_m", "size_flank_m", "size_crack_m", "size_crack_tip_m"):
            check_range(f"fem.{name}", getattr(self, name), 1e-7, 1e-2, unit="m")
        if self.crack_face_friction != "stuck":
            if isinstance(self.crack_face_friction, str):
                raise ParameterError(f"fem.crack_face_friction = {self.crack_face_friction!r}: a number in "
                                     "[0, 100] or 'stuck'")
            check_range("fem.crack_face_friction", self.crack_face_friction, 0.0, 100.0)
        check_integer("fem.path_samples", self.path_samples, 2, 2000)
        check_integer("fem.mouth_samples", self.mouth_samples, 0, 2000)
        check_range("fem.mouth_window_m", self.mouth_window_m, 0.0, 1e-2, unit="m")
        check_integer("fem.contact_iterations", self.contact_iterations, 1, 1000)

    @classmethod
    def from_config(cls, config: dict[str, Any]) -> "FEMSettings":
        """Build from the ``fem`` section of a configuration."""
        return cls(**config["fem"])

    def scaled(self, factor: float) -> "FEMSettings":
        """The same settings with every element size multiplied by ``factor``."""
        sizes = {k: getattr(self, k) * factor for k in ("size_far_m", "size_flank_m", "size_crack_m", "size_crack_tip_m")}
        return replace(self, **sizes)
