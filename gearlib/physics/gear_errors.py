"""Manufacturing errors of both gears and the static transmission error they make.

A specimen's gears carry errors of every tooth flank (the drive flanks that mesh). In the mesh
model (:mod:`gearlib.dynamics.model`) they enter as the static transmission error e(theta) added to the
relative displacement u along the line of action: a flank with excess material (a positive
deviation) meets its mate early, as if u were larger.

Tolerances (ISO 1328-1:2013, flank tolerance class A = 1..11, formulas in µm with the reference
diameter d and the normal module m_n in mm; step factor sqrt(2)^(A - 5) of clause 5.2.2):

* single pitch f_pT = (0.001 d + 0.4 m_n + 5) sqrt(2)^(A-5)                 eq. (5)
* total cumulative pitch F_pT = (0.002 d + 0.55 sqrt(d) + 0.7 m_n + 12) sqrt(2)^(A-5)   eq. (6)
* profile slope f_HaT = (0.4 m_n + 0.001 d + 4) sqrt(2)^(A-5)               eq. (7)
* profile form f_faT = (0.55 m_n + 5) sqrt(2)^(A-5)                         eq. (8)
* total profile F_aT = sqrt(f_HaT^2 + f_faT^2), of the unrounded parts      eq. (9)
* runout F_rT = 0.9 F_pT                                    informative annex E, eq. (E.1)

each rounded as clause 5.2.3 says (above 10 µm to 1 µm, 5 to 10 µm to 0.5 µm, below 5 µm to
0.1 µm); validity 5 mm <= d <= 15000 mm, 0.5 mm <= m_n <= 70 mm. The formulas were checked
against three independent implementations in public repositories (search of public code, no copy
of the standard at hand); two of them, and the one citing the German edition DIN ISO 1328-1:2018
page by page for (5), (6) and (E.1), agree on every formula above; that one reads sqrt(m_n) in (7)
and (8), the others m_n. gearlib uses m_n: at m_n = 1.5 mm the two readings differ by 0.11 µm in
f_HaT and 0.15 µm in f_faT at class 5 (2 % and 3 %).

Errors drawn per specimen (:func:`draw_iso1328`), every tooth of both gears, independently,
with the tolerance at ``tolerance_sigmas`` (default 3) standard deviations, so each drawn
deviation lies within its tolerance with probability erf(3 / sqrt 2) = 99.73 %:

* **pitch**: the position P_i of each flank on the reference circle (arc) is normal with
  standard deviation f_pT / (3 sqrt 2), made zero-mean over the teeth (a common offset is a rigid
  rotation). The single pitch deviation f_pt,i = P_i - P_(i-1) is then normal with standard
  deviation f_pT / 3. Along the line of action a flank is displaced by P_i cos(alpha).
* **profile slope** f_Ha,i: normal, standard deviation f_HaT / 3: a deviation growing linearly
  along the profile, f_Ha xi, xi in [-1/2, 1/2] the position on the tooth's own profile over its
  path of contact (-1/2 at its root end).
* **profile form** f_fa,i: normal, standard deviation f_faT / 3: the quadratic
  f_fa (4 xi^2 - 1/3), orthogonal to the mean line (its least-squares line is zero), so the form
  deviation (the range about the mean line) is |f_fa|; its sign is that of the curvature.
* **runout**: the eccentricity vector of each gear is normal in both components with standard
  deviation F_rT / (2 sqrt(-2 ln(1 - 0.9973))), so that the radial runout F_r = 2 |e| (a ball
  probe in the tooth spaces) lies within F_rT with probability 99.73 % (Rayleigh). The
  eccentricity moves the gear's flanks along the line of action by |e| cos(phi - phi_e), phi the
  gear's rotation angle: once per revolution of that gear.

Derived sizes (the total cumulative pitch deviation F_p, with the eccentricity's share, and the
total profile deviation F_a) are not drawn against their tolerances; their compliance is what
these draws give (:meth:`GearErrors.summary` reports them). Per gear rather than per deviation
(2000 draws at class 5; pinion / gear): the largest |f_pt| of all teeth, eccentricity included,
is within f_pT for 88 % / 80 % of the gears (0.9973^z over the teeth), F_p within F_pT for 99.0 % /
98.2 %, the largest F_a within F_aT for 96 % / 91 %, F_r within F_rT for 99.8 % / 99.9 %: an
inspection of every tooth would reject some of these gears as outside class 5.

Static transmission error (:func:`mesh_excitation`): with z1 = 36 and z2 = 90 the pairing of
pinion tooth i (0 = the cracked one) and gear tooth j repeats every lcm(z1, z2) = 180 meshes,
5 pinion revolutions. The n-th pair to enter contact (n = 0 at angle 0) is pinion tooth n mod z1
with gear tooth n mod z2. Each pair's deviation is the sum of both flanks' (pitch, slope, form at
its contact position); while two pairs are in contact they act as parallel springs and the
excitation is the stiffness-weighted mean sum_p k_p e_p / sum_p k_p, to which each gear's
eccentricity is added (it moves every pair alike). The stiffness table (one pinion revolution) is
tiled over the same period. When the gear carries no error (the ``ideal`` model) the period is one
pinion revolution.

Limitations. The stiffness-weighted mean assumes every pair in the contact zone stays loaded. A
pair whose deviation falls short of the other's by more than the teeth's deflection unloads, and
then the true excitation is the other pair's alone. :func:`unloaded_fraction` measures how often
that happens: for the realistic variant's specimens 0-2 (class 5), healthy, 1000 rpm, over one
hunting period, a pair would unload in 5.0-8.1 % of the samples at 20 N·m, 0-0.22 % at 40 N·m and
0-0.03 % at 60 N·m; the mesh as a whole never opened (u - b_n/2 >= 0.22 µm). Only the eccentricity's
component along the line of action is modelled; the component across it changes the centre
distance (backlash, contact ratio) and is left out, as are helix deviations (a spur pair of the
2-D model) and tooth-to-tooth correlation beyond the stated draws.

What runout does here (:func:`runout_modulation`): the drive train is free to turn, so the
kinematic once-per-revolution error is followed by the rigid-body rotation and only the inertia
force of following it loads the mesh. At class-5 runouts (e of 0.6-4.3 µm) and 40 N·m, 1000 rpm
that is a modulation m of 0.3-15e-6, sidebands of m/2 of each mesh line: far below what the same
specimens' pitch and profile deviations put at every shaft order (2-9 mm/s² of ``acc_y2`` at
orders 0.4 to 2; the runout's sidebands reach about 3e-5 m/s² at the strongest mesh line, 4 m/s² at order 72).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from gearlib.core.parameters import GearPair, ParameterError, check_integer, check_range
from gearlib.physics.geometry import mesh_geometry

ERROR_MODELS = ("ideal", "iso1328")
"""``ideal``: one profile offset per pinion tooth (the idealised gears); ``iso1328``: both gears
at a flank tolerance class."""

ISO_CLASSES = range(1, 12)
"""Flank tolerance classes of ISO 1328-1:2013 (1 the finest)."""


def round_tolerance_um(value_um: float) -> float:
    """A tolerance [µm] rounded as ISO 1328-1:2013 clause 5.2.3 (half up; values are positive)."""
    if value_um > 10.0:
        return float(math.floor(value_um + 0.5))
    if value_um >= 5.0:
        return math.floor(value_um * 2.0 + 0.5) / 2.0
    return math.floor(value_um * 10.0 + 0.5) / 10.0


def iso1328_tolerances(grade: int, module_m: float, reference_diameter_m: float) -> dict[str, float]:
    """Flank tolerances of one gear at an ISO 1328-1:2013 class (formulas: module docstring).

    Parameters
    ----------
    grade : int
        Flank tolerance class A, 1..11.
    module_m : float
        Normal module m_n [m], 0.5 mm to 70 mm.
    reference_diameter_m : float
        Reference diameter d [m], 5 mm to 15 m.

    Returns
    -------
    dict
        ``single_pitch`` f_pT, ``total_cumulative_pitch`` F_pT, ``profile_slope`` f_HaT,
        ``profile_form`` f_faT, ``total_profile`` F_aT and ``runout`` F_rT [m], each rounded
        by clause 5.2.3.
    """
    grade = check_integer("grade", grade, ISO_CLASSES.start, ISO_CLASSES.stop - 1)
    m = check_range("module_m", module_m, 0.5e-3, 70e-3, unit="m", reason="ISO 1328-1:2013 scope") * 1e3
    d = check_range("reference_diameter_m", reference_diameter_m, 5e-3, 15.0, unit="m",
                    reason="ISO 1328-1:2013 scope") * 1e3
    step = math.sqrt(2.0) ** (grade - 5)
    slope = (0.4 * m + 0.001 * d + 4.0) * step
    form = (0.55 * m + 5.0) * step
    cumulative = (0.002 * d + 0.55 * math.sqrt(d) + 0.7 * m + 12.0) * step
    um = {
        "single_pitch": (0.001 * d + 0.4 * m + 5.0) * step,
        "total_cumulative_pitch": cumulative,
        "profile_slope": slope,
        "profile_form": form,
        "total_profile": math.hypot(slope, form),
        "runout": 0.9 * cumulative,
    }
    return {name: round_tolerance_um(v) * 1e-6 for name, v in um.items()}


@dataclass(frozen=True)
class GearErrors:
    """The drawn errors of one gear's drive flanks, every length along the line of action.

    Attributes
    ----------
    flank_position_m : numpy.ndarray
        Position deviation of each tooth's flank (pitch), zero mean [m]; tooth 0 first.
    profile_slope_m : numpy.ndarray
        Profile slope deviation f_Ha of each tooth [m] (its deviation is f_Ha xi).
    profile_form_m : numpy.ndarray
        Signed profile form deviation f_fa of each tooth [m] (its deviation is f_fa (4 xi^2 - 1/3)).
    eccentricity_m : float
        Eccentricity |e| of the gear on its shaft [m]; the radial runout is F_r = 2 |e|.
    eccentricity_phase_rad : float
        Gear rotation angle at which the eccentricity points along the line of action [rad].
    """

    flank_position_m: np.ndarray
    profile_slope_m: np.ndarray
    profile_form_m: np.ndarray
    eccentricity_m: float = 0.0
    eccentricity_phase_rad: float = 0.0

    @classmethod
    def none(cls, teeth: int) -> "GearErrors":
        """A gear without errors."""
        zeros = np.zeros(int(teeth))
        return cls(zeros, zeros, zeros)

    @property
    def teeth(self) -> int:
        return self.flank_position_m.size

    def is_perfect(self) -> bool:
        """Whether the gear carries no error at all."""
        return not (self.flank_position_m.any() or self.profile_slope_m.any() or self.profile_form_m.any()
                    or self.eccentricity_m)

    def deviation_m(self, teeth: np.ndarray, xi: np.ndarray) -> np.ndarray:
        """Deviation [m] of ``teeth`` at profile positions ``xi`` (their own profile, -1/2 at the root end)."""
        return (self.flank_position_m[teeth] + self.profile_slope_m[teeth] * xi
                + self.profile_form_m[teeth] * (4.0 * xi * xi - 1.0 / 3.0))

    def summary(self, pressure_angle_rad: float) -> dict[str, float]:
        """Measured-style sizes [m]: the largest |f_pt|, F_p, the largest |f_Ha|, |f_fa| and F_a,
        and F_r, pitch values on the reference circle (line of action / cos alpha) including the
        eccentricity's share of each flank's position."""
        z = self.teeth
        on_circle = (self.flank_position_m + self.eccentricity_m
                     * np.cos(2.0 * np.pi * np.arange(z) / z - self.eccentricity_phase_rad)) / math.cos(pressure_angle_rad)
        xi = np.linspace(-0.5, 0.5, 201)
        profile = self.deviation_m(np.arange(z)[:, None], xi[None, :]) - self.flank_position_m[:, None]
        return {
            "single_pitch_max_m": float(np.max(np.abs(on_circle - np.roll(on_circle, 1)))),
            "cumulative_pitch_m": float(np.ptp(on_circle)),
            "profile_slope_max_m": float(np.max(np.abs(self.profile_slope_m))),
            "profile_form_max_m": float(np.max(np.abs(self.profile_form_m))),
            "total_profile_max_m": float(np.max(np.ptp(profile, axis=1))),
            "runout_m": 2.0 * float(self.eccentricity_m),
        }


@dataclass(frozen=True)
class PairErrors:
    """The errors of a specimen's pinion and gear, and the model and class they were drawn at.

    Attributes
    ----------
    pinion, gear : GearErrors
    model : str
        One of :data:`ERROR_MODELS`.
    grade : int or None
        ISO 1328-1 flank tolerance class (``iso1328``), else None.
    """

    pinion: GearErrors
    gear: GearErrors
    model: str
    grade: int | None = None

    def period_revolutions(self) -> int:
        """Pinion revolutions over which the excitation repeats: lcm(z1, z2) / z1, or 1 if the gear is perfect."""
        z1, z2 = self.pinion.teeth, self.gear.teeth
        return 1 if self.gear.is_perfect() else math.lcm(z1, z2) // z1

    def summary(self, gears: GearPair) -> dict[str, Any]:
        """JSON-ready record: the model, class, tolerances and the drawn values and sizes of both gears."""
        out: dict[str, Any] = {"model": self.model, "grade": self.grade}
        for name, errors, teeth in (("pinion", self.pinion, gears.teeth_pinion), ("gear", self.gear, gears.teeth_gear)):
            if self.grade is not None:
                out[f"{name}_tolerances_m"] = iso1328_tolerances(self.grade, gears.module_m, gears.module_m * teeth)
            out[f"{name}_sizes_m"] = errors.summary(gears.pressure_angle_rad)
            out[f"{name}_flank_position_m"] = [float(v) for v in errors.flank_position_m]
            out[f"{name}_profile_slope_m"] = [float(v) for v in errors.profile_slope_m]
            out[f"{name}_profile_form_m"] = [float(v) for v in errors.profile_form_m]
            out[f"{name}_eccentricity_m"] = float(errors.eccentricity_m)
            out[f"{name}_eccentricity_phase_rad"] = float(errors.eccentricity_phase_rad)
        return out


RAYLEIGH_3SIGMA = math.sqrt(-2.0 * math.log(1.0 - math.erf(3.0 / math.sqrt(2.0))))
"""|e| / sigma of a Rayleigh variable at the normal 3-sigma coverage, 99.73 % (3.44)."""


def _draw_gear(rng: np.random.Generator, tolerances: dict[str, float], teeth: int, pressure_angle_rad: float,
               tolerance_sigmas: float) -> GearErrors:
    """One gear's errors (distributions: module docstring), in a fixed draw order."""
    n = tolerance_sigmas
    positions = rng.normal(0.0, tolerances["single_pitch"] / (n * math.sqrt(2.0)), teeth)
    positions -= positions.mean()
    slope = rng.normal(0.0, tolerances["profile_slope"] / n, teeth)
    form = rng.normal(0.0, tolerances["profile_form"] / n, teeth)
    # sigma of each eccentricity component: F_r = 2|e| reaches F_rT at the same coverage as n sigma
    coverage = math.erf(n / math.sqrt(2.0))
    sigma_e = tolerances["runout"] / (2.0 * math.sqrt(-2.0 * math.log(1.0 - coverage)))
    ex, ey = rng.normal(0.0, sigma_e, 2)
    return GearErrors(positions * math.cos(pressure_angle_rad), slope, form, float(math.hypot(ex, ey)),
                      float(math.atan2(ey, ex)))


def draw_iso1328(seed_sequence: np.random.SeedSequence, gears: GearPair, grade: int,
                 tolerance_sigmas: float = 3.0) -> PairErrors:
    """Draw both gears' errors at an ISO 1328-1:2013 flank tolerance class.

    Parameters
    ----------
    seed_sequence : numpy.random.SeedSequence
        The specimen's errors stream (:func:`gearlib.core.seeds.specimen_seed`).
    gears : GearPair
        Module, tooth numbers (reference diameters m z) and pressure angle.
    grade : int
        Flank tolerance class, 1..11.
    tolerance_sigmas : float
        Standard deviations each tolerance lies from zero (3: 99.73 % within), in [1, 6].

    Returns
    -------
    PairErrors
    """
    sigmas = check_range("tolerance_sigmas", tolerance_sigmas, 1.0, 6.0)
    rng = np.random.default_rng(seed_sequence)
    drawn = [_draw_gear(rng, iso1328_tolerances(grade, gears.module_m, gears.module_m * z), z,
                        gears.pressure_angle_rad, sigmas) for z in (gears.teeth_pinion, gears.teeth_gear)]
    return PairErrors(drawn[0], drawn[1], "iso1328", int(grade))


def draw_ideal(seed_sequence: np.random.SeedSequence, gears: GearPair, tooth_error_std_m: float) -> PairErrors:
    """The idealised gears: one offset per pinion tooth, normal with ``tooth_error_std_m`` [m], zero mean;
    a perfect gear."""
    check_range("tooth_error_std_m", tooth_error_std_m, 0.0, 1e-4, unit="m")
    z1 = gears.teeth_pinion
    offsets = np.random.default_rng(seed_sequence).normal(0.0, tooth_error_std_m, size=z1)
    zeros = np.zeros(z1)
    return PairErrors(GearErrors(offsets - offsets.mean(), zeros, zeros), GearErrors.none(gears.teeth_gear), "ideal")


def draw_errors(seed_sequence: np.random.SeedSequence, errors: dict[str, Any], gears: GearPair) -> PairErrors:
    """A specimen's errors from a variant's ``errors`` section (``model`` and its keys)."""
    model = errors.get("model")
    if model == "ideal":
        return draw_ideal(seed_sequence, gears, errors["tooth_error_std_m"])
    if model == "iso1328":
        return draw_iso1328(seed_sequence, gears, errors["grade"], errors["tolerance_sigmas"])
    raise ParameterError(f"errors.model = {model!r} is not one of {list(ERROR_MODELS)}")


@dataclass(frozen=True)
class MeshExcitation:
    """Mesh stiffness and static transmission error over one period of the tooth pairings.

    Attributes
    ----------
    stiffness_N_per_m : numpy.ndarray
        Mesh stiffness k_m, the one-revolution table tiled over the period [N/m].
    static_error_m : numpy.ndarray
        Static transmission error e on the same grid [m].
    pair_spread_m : numpy.ndarray
        How far the pair with the smallest deviation falls short of e, e - min_p e_p, over the
        pairs in contact (0 in single contact) [m]: that pair unloads when the teeth are
        deflected by less.
    revolutions : int
        Pinion revolutions the tables span.
    """

    stiffness_N_per_m: np.ndarray
    static_error_m: np.ndarray
    pair_spread_m: np.ndarray
    revolutions: int


def mesh_excitation(errors: PairErrors, stiffness_table, gears: GearPair) -> MeshExcitation:
    """The static transmission error of a specimen's errors on the stiffness table's grid.

    Parameters
    ----------
    errors : PairErrors
    stiffness_table : pandas.DataFrame
        Mesh stiffness over one pinion revolution (:func:`gearlib.physics.mesh_stiffness.mesh_stiffness_revolution`):
        ``pair_1_N_per_m`` (the pair that entered last) and ``pair_2_N_per_m`` (the one before,
        0 in single contact), N samples from angle 0, N a multiple of z1. Where neither pair is in contact
        (a missing tooth) the static error joins the contacts either side linearly.
    gears : GearPair
        Tooth numbers and the path of contact (for the profile positions).

    Returns
    -------
    MeshExcitation
        Over :meth:`PairErrors.period_revolutions` pinion revolutions.
    """
    z1, z2 = gears.teeth_pinion, gears.teeth_gear
    if errors.pinion.teeth != z1 or errors.gear.teeth != z2:
        raise ParameterError(f"errors of {errors.pinion.teeth} and {errors.gear.teeth} teeth do not fit "
                             f"z1 = {z1}, z2 = {z2}")
    k_new_rev = stiffness_table["pair_1_N_per_m"].to_numpy(dtype=float)
    k_old_rev = stiffness_table["pair_2_N_per_m"].to_numpy(dtype=float)
    n_rev = k_new_rev.size
    if n_rev % z1:
        raise ParameterError(f"the stiffness table's {n_rev} samples are not a multiple of z1 = {z1}")
    per_mesh = n_rev // z1
    revolutions = errors.period_revolutions()
    i = np.arange(revolutions * n_rev)
    k_new, k_old = np.tile(k_new_rev, revolutions), np.tile(k_old_rev, revolutions)
    mesh = i // per_mesh  # the n-th pair to enter contact is the newest one
    since = i % per_mesh  # samples since it entered
    step = 2.0 * np.pi / n_rev
    contact = mesh_geometry(gears).contact_angle_rad
    deviations = []
    for n, samples in ((mesh, since), (mesh - 1, since + per_mesh)):
        xi = samples * step / contact - 0.5  # -1/2 at the pinion's root end, which meets the gear's tip
        deviations.append(errors.pinion.deviation_m(n % z1, xi) + errors.gear.deviation_m(n % z2, -xi))
    e_new, e_old = deviations
    k = k_new + k_old
    touching = k > 0.0
    weighted = np.divide(k_new * e_new + k_old * e_old, k, out=np.zeros_like(k), where=touching)
    if not touching.all():
        # No pair in contact (a missing tooth): no force whatever e is, so e there only joins its two
        # contacts, linearly and periodically, that its rate stays bounded where the contact resumes.
        weighted[~touching] = np.interp(i[~touching], i[touching], weighted[touching], period=i.size)
    spread = np.where(k_old > 0.0, weighted - np.minimum(e_new, e_old), 0.0)
    angle = i * step
    runout = (errors.pinion.eccentricity_m * np.cos(angle - errors.pinion.eccentricity_phase_rad)
              + errors.gear.eccentricity_m * np.cos(angle * z1 / z2 - errors.gear.eccentricity_phase_rad))
    return MeshExcitation(k_new + k_old, weighted + runout, spread, revolutions)


def runout_modulation(system, errors: PairErrors, input_torque_Nm: float, speed_rpm: float) -> dict[str, dict[str, float]]:
    """What the model predicts for each gear's eccentricity: a once-per-revolution load modulation.

    An eccentricity moves the flanks along the line of action by e(t) = |e| cos(Omega t + phi),
    Omega the gear's angular speed, a purely kinematic error at a frequency far below every mode
    (the lowest non-rigid one is near 1 kHz). The drive train is free to turn (constant torques
    at both ends, no speed control), so its relative rigid-body rotation follows the error and the
    teeth stay deflected alike, but following it takes a force: with z = x + e (x the rigid-body
    approach along the line of action, m_eq = 1 / (r_b1^2 / J1 + r_b2^2 / J2), J1 and J2 the
    moments of inertia of the whole pinion and gear lines) m_eq (z'' - e'') = F_mean - F and
    F = k z + c_m z', so F - F_mean = m_eq e'' (k + i c_m Omega) / (k - m_eq Omega^2 + i c_m Omega),
    which for Omega << sqrt(k / m_eq) is |F_dyn| = m_eq Omega^2 |e| at that order: the mesh damping
    acts on z' and adds nothing first-order. A response linear in the load then carries sidebands
    of relative size m / 2 each side of every mesh harmonic, m = |F_dyn| / F_mean.

    Parameters
    ----------
    system : gearlib.core.parameters.System
        Inertias I_1..I_6 and the gears.
    errors : PairErrors
        Their eccentricities.
    input_torque_Nm : float
        T_p [N·m]; F_mean = T_p / r_b1.
    speed_rpm : float
        Pinion speed [rpm].

    Returns
    -------
    dict
        Per gear (``pinion``, ``gear``): ``order`` (its shaft frequency in pinion orders),
        ``force_N`` (|F_dyn| [N], the mesh force's line at that order), ``modulation`` (m [-])
        and ``sideband_ratio`` (m / 2 [-]).
    """
    geo = mesh_geometry(system.gears)
    r1, r2 = geo.pinion.base_radius_m, geo.gear.base_radius_m
    inertia = system.inertia_kg_m2
    m_eq = 1.0 / (r1**2 / sum(inertia[:3]) + r2**2 / sum(inertia[3:]))
    mean_force = check_range("input_torque_Nm", input_torque_Nm, 0.0, low_open=True, unit="N·m") / r1
    pinion_rad_s = 2.0 * math.pi * check_range("speed_rpm", speed_rpm, 0.0, low_open=True, unit="rpm") / 60.0
    z1, z2 = system.gears.teeth_pinion, system.gears.teeth_gear
    out = {}
    for name, gear, order in (("pinion", errors.pinion, 1.0), ("gear", errors.gear, z1 / z2)):
        force = m_eq * (order * pinion_rad_s) ** 2 * gear.eccentricity_m
        out[name] = {"order": order, "force_N": force, "modulation": force / mean_force,
                     "sideband_ratio": 0.5 * force / mean_force}
    return out


def unloaded_fraction(dte_m: np.ndarray, time_s: np.ndarray, speed_rpm: float, excitation: MeshExcitation,
                      backlash_m: float) -> float:
    """Share of a run's samples at which a pair in contact would carry a negative load.

    The model's u (channel ``dte``) is x + e, x the rigid-body approach of the flanks along the
    line of action. Pair p is compressed by x + e_p - b_n / 2 = u - b_n / 2 - (e - e_p); the
    stiffness-weighted excitation assumes this is positive for every pair in contact. Returns the
    fraction of samples where u - b_n / 2 < e - min_p e_p (:attr:`MeshExcitation.pair_spread_m`,
    read at each sample's nominal pinion angle), i.e. where the weighted mean is not what the
    teeth do.

    Parameters
    ----------
    dte_m, time_s : numpy.ndarray
        The run's ``dte`` [m] and ``time_s`` [s] columns.
    speed_rpm : float
        Pinion speed [rpm].
    excitation : MeshExcitation
        The run's excitation.
    backlash_m : float
        Total backlash b_n [m].
    """
    n = excitation.pair_spread_m.size
    position = np.asarray(time_s) * speed_rpm / 60.0 * n / excitation.revolutions
    spread = excitation.pair_spread_m[np.rint(position).astype(np.int64) % n]  # the nearest table sample
    return float(np.mean(np.asarray(dte_m) - 0.5 * backlash_m < spread))
