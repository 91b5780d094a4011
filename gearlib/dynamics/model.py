"""The 12-degree-of-freedom bending-torsion model of the gear-rotor-bearing system.

Six disks carry one translation y_i (along the line of action) and one torsion theta_i each:
bearing/shaft stations 1 and 3 and the pinion 2 on the pinion shaft, stations 4 and 6 and the
gear 5 on the gear shaft. Shaft bending (k_sp, c_sp; k_sg, c_sg) couples y1-y2-y3 and
y4-y5-y6, bearings (k_bp, c_bp; k_bg, c_bg) hold stations 1, 3, 4, 6 to the ground, shaft
torsion (k_tp, c_tp; k_tg, c_tg) couples theta1-theta2-theta3 and theta4-theta5-theta6. The mesh
is a spring-damper along the line of action acting on the relative displacement

    u = y2 - y5 + r_b1 theta2 - r_b2 theta5 + e(theta)

(base radii r_b1, r_b2; e an optional static transmission error, positive where excess
material deflects the teeth further), with the force

    F_m = k_m(theta) f(u) + c_m du/dt   while the teeth touch (|u| > b_n/2),
    F_m = 0                             inside the backlash (|u| <= b_n/2),

where f is the backlash function (dead zone of +-b_n/2). The paper writes c_m f(du/dt), a
backlash function applied to a velocity; damping the relative velocity only in contact is the
usual model and the default here (``damping_across_gap=True`` damps across the gap too, for
comparison; the two differ only when the teeth separate). As in every spring-damper contact,
F_m can turn slightly negative just before separation, when the damper pulls. T_p drives disk 1,
T_e = T_p z2 / z1 loads disk 6. Everything is in SI units.

Rigid-body rotation and vibration
    Each disk's angle is its line's nominal rotation plus its torsional coordinate:
    phi_i = rho_i Phi(t) + theta_i, with rho_i = 1 on the pinion line (disks 1, 2, 3) and
    rho_i = z1 / z2 = r_b1 / r_b2 on the gear line (4, 5, 6), Phi(t) = int_0^t Omega dt' the
    nominal angle of the drive's speed profile [rad] (:mod:`gearlib.dynamics.speed_profile`;
    Omega t at constant speed). The gear's coordinates count in its own sense of rotation, so
    the nominal rotation is theta-free: it twists no shaft and leaves u unchanged
    (r_b1 Phi - r_b2 rho Phi = 0), and only the theta_i enter the forces. They still hold the
    free torsional chain's rigid-body mode (1, 1, 1, rho, rho, rho) of zero frequency, which the
    balanced torques leave unloaded (T_p - rho T_e = 0).

Inertial torques of a speed profile
    With J_i d²phi_i/dt² = J_i (rho_i dOmega/dt + d²theta_i/dt²), an accelerating drive puts
    the inertial torque -J_i rho_i dOmega/dt [N·m] on each disk i in these coordinates: -J_i
    dOmega/dt on disks 1-3 and -J_i (z1/z2) dOmega/dt on disks 4-6 (``Model.inertial_torques``). The speed is imposed on the
    rigid-body rotation: the drive (disk 1) supplies, beside T_p, the feed-forward torque
    J_eq dOmega/dt with J_eq = sum_i rho_i² J_i (the train's inertia referred to the pinion
    shaft), the torque a speed-controlled motor with ideal feed-forward and no feedback (gains
    0) gives. The generalised force on the rigid-body mode is then J_eq dOmega/dt - sum_i
    rho_i² J_i dOmega/dt = 0, so the train follows Phi(t) exactly and every disk, the drive's
    included, vibrates freely about it as at constant speed; at constant speed the model is the
    constant-speed model. Quasi-statically the gear line's inertia torque passes through the
    mesh: the mean mesh force is (T_e + rho (J_4 + J_5 + J_6) dOmega/dt) / r_b2.

How the speed is reached: the drive's speed loop and the load
    By default (``speed_loop_bandwidth_hz = 0``) the speed is imposed as above: the ideal
    feed-forward drive, gains 0, the paper's model. A load torque that fluctuates,
    T_e(t) = T_e0 (1 + r(t)) on disk 6 (:mod:`gearlib.dynamics.load_torque`), puts rho T_e0 r(t)
    on the rigid-body mode, which has no stiffness: the speed is then reached through a PI
    speed loop on the motor (:mod:`gearlib.dynamics.drive`), a damper K_p = J_eq omega_c
    [N·m·s/rad] and a spring K_i = J_eq omega_c² / 4 [N·m/rad] from theta1 to the ground
    (``drive_damping``, ``drive_stiffness``), omega_c = 2 pi f_c the loop's crossover (the
    symmetric optimum with a = 4): the rigid-body pair of eigenvalues moves from 0 to the
    double pole -omega_c / 2 (at 10 Hz: K_p = 0.081 N·m·s/rad, K_i = 1.28 N·m/rad, poles
    -31.4 1/s for the default J_eq = 1.29e-3 kg·m²). The load's fluctuation turns the speed
    at disk 1 by -rho s dT_e / (J_eq s² + K_p s + K_i) and, quasi-statically, passes through
    the mesh: the mean mesh force follows T_e(t) / r_b2.

The pinion's angle at the mesh
    ``mesh_angle = "nominal"`` reads k_m and e at the nominal angle Phi(t) (the paper's model).
    ``"actual"`` reads them at the pinion's actual angle Phi(t) + theta_2 - theta_2s, theta_2s
    its coordinate in the static equilibrium at angle 0 (``Model.static_state``, where a run
    starts), so that the tables' angle 0 is the pinion's position at t = 0 under both readings.
    The force stays r_b F_m on each gear: an involute contact's force acts along the line of
    action wherever the contact sits, so no torque (1/2) dk_m/dphi f(u)² joins it; the angle
    only says where on the path the contact is.

The paper integrates a dimensionless form (time omega_n t, displacements over b_c = b_n / 2).
Its torsional coordinate theta_i / b_c mixes radians and metres, and its coefficients
k / (m_i b_c omega_n^2) carry a spurious 1/b_c; :func:`to_dimensionless` gives the consistent
form (torsion scaled as r_b theta / b_c, coefficients k / (m_i omega_n^2)) as a change of
variables of the same model, integrated by the same engine.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np
import scipy.linalg

from gearlib.physics.geometry import tooth_profile
from gearlib.core.parameters import GearPair, ParameterError, System, check_integer, load_torque_Nm
from gearlib.dynamics import _kernels, drive, load_torque
from gearlib.dynamics.load_torque import LoadTorque
from gearlib.dynamics.speed_profile import SpeedProfile, as_profile

N_DOF = 12
DOF_NAMES = tuple(f"y{i}" for i in range(1, 7)) + tuple(f"theta{i}" for i in range(1, 7))
_Y = {i: i - 1 for i in range(1, 7)}  # disk number -> index of its translation
_TH = {i: i + 5 for i in range(1, 7)}  # disk number -> index of its torsion
# The element layout (the kernels of gearlib.dynamics._kernels are written out for it):
# shaft elements: bending y1-y2, y2-y3 (pinion shaft), y4-y5, y5-y6 (gear shaft), then torsion
COUPLINGS = (("y1", "y2"), ("y2", "y3"), ("y4", "y5"), ("y5", "y6"),
             ("theta1", "theta2"), ("theta2", "theta3"), ("theta4", "theta5"), ("theta5", "theta6"))
GROUNDS = ("y1", "y3", "y4", "y6")  # bearings
MESH_DOFS = ("y2", "y5", "theta2", "theta5")  # coordinates in u, weights (1, -1, r_b1, -r_b2)
_COUPLING_DOFS = np.array([[DOF_NAMES.index(a), DOF_NAMES.index(b)] for a, b in COUPLINGS], dtype=np.int64)
_GROUND_DOFS = np.array([DOF_NAMES.index(a) for a in GROUNDS], dtype=np.int64)
_MESH_DOFS = np.array([DOF_NAMES.index(a) for a in MESH_DOFS], dtype=np.int64)
assert DOF_NAMES[_kernels.PINION_TORSION] == "theta2"  # the kernels read the pinion's angle there
MESH_ANGLES = ("nominal", "actual")  # where the mesh tables are read (module docstring)


def base_radii_m(gears: GearPair) -> tuple[float, float]:
    """Base radii r_b1 (pinion) and r_b2 (gear) [m]: the mesh's lever arms on the line of action."""
    return (tooth_profile(gears.teeth_pinion, gears).base_radius_m,
            tooth_profile(gears.teeth_gear, gears).base_radius_m)


@dataclass(frozen=True, eq=False)
class Model:
    """The model as plain float64 arrays, the form the kernels integrate.

    Generalised coordinates q (``DOF_NAMES`` order: y1..y6 [m], theta1..theta6 [rad]); the state
    is x = (q, dq/dt). Each linear element acts on a pair of coordinates (or one coordinate and
    the ground) with a force k dq + c d(dq)/dt; the element layout is fixed (``COUPLINGS``,
    ``GROUNDS``, ``MESH_DOFS``).

    Attributes
    ----------
    mass : ndarray, shape (12,)
        Masses m_i [kg] (translations) and inertias I_i [kg·m²] (torsions).
    external_force : ndarray, shape (12,)
        Constant generalised forces [N, N·m]: T_p on theta1, -T_e on theta6.
    coupling_stiffness, coupling_damping : ndarray, shape (8,)
        Stiffness [N/m or N·m/rad] and damping [N·s/m or N·m·s/rad] of the shaft elements
        joining the coordinate pairs of ``COUPLINGS``.
    ground_stiffness, ground_damping : ndarray, shape (4,)
        Stiffness [N/m] and damping [N·s/m] of the bearings holding ``GROUNDS``.
    mesh_coefficients : ndarray, shape (4,)
        Weights of the ``MESH_DOFS`` coordinates in u (1, -1, r_b1, -r_b2) [1, m/rad].
    stiffness_table : ndarray, shape (N,)
        Mesh stiffness k_m over the tables' period (R pinion revolutions) from angle 0, uniformly
        sampled [N/m].
    error_table : ndarray, shape (N,)
        Static transmission error e added to u, same grid [m] (zeros if none).
    table_rate : float
        Table samples passed per unit time at the speed profile's start speed n_0, N n_0 / (60 R)
        [1/s], R the pinion revolutions the tables span (the constant-speed engine's rate).
    samples_per_rad : float
        Table samples per radian of pinion angle, N / (2 pi R) [1/rad].
    speed_profile : SpeedProfile
        The drive's nominal speed n(t) (:mod:`gearlib.dynamics.speed_profile`).
    mesh_angle : str
        Where the tables are read: ``"nominal"`` or ``"actual"`` angle (module docstring).
    half_backlash : float
        b_n / 2 [m].
    mesh_damping : float
        c_m [N·s/m].
    damping_across_gap : bool
        Whether the mesh damper also acts inside the backlash.
    mean_mesh_stiffness : float
        k_m0 [N/m], where the system is linearised by default.
    drive_stiffness, drive_damping : float
        The drive's speed loop as a spring K_i [N·m/rad] and a damper K_p [N·m·s/rad] from
        theta1 to the ground (module docstring); 0 for the ideal drive.
    load : LoadTorque
        The load torque's fluctuation about T_e0 (:mod:`gearlib.dynamics.load_torque`).
    """

    mass: np.ndarray
    external_force: np.ndarray
    coupling_stiffness: np.ndarray
    coupling_damping: np.ndarray
    ground_stiffness: np.ndarray
    ground_damping: np.ndarray
    mesh_coefficients: np.ndarray
    stiffness_table: np.ndarray
    error_table: np.ndarray
    table_rate: float
    half_backlash: float
    mesh_damping: float
    damping_across_gap: bool
    mean_mesh_stiffness: float
    samples_per_rad: float
    speed_profile: SpeedProfile
    mesh_angle: str = "nominal"
    drive_stiffness: float = 0.0
    drive_damping: float = 0.0
    load: LoadTorque = field(default_factory=load_torque.constant)

    @property
    def uses_angle_kernel(self) -> bool:
        """Whether the mesh is read at a state-dependent angle, the speed or the load varies or the
        speed loop acts (:func:`gearlib.dynamics._kernels.rk4_run_angle`), not the ideal drive at Omega t (``rk4_run``)."""
        return (self.mesh_angle == "actual" or not self.speed_profile.is_constant or not self.load.is_constant
                or self.drive_stiffness != 0.0 or self.drive_damping != 0.0)

    def _line_ratios(self) -> np.ndarray:
        """rho_i on each torsion: 1 on the pinion line, r_b1 / r_b2 on the gear line; 0 on the translations."""
        rho = np.zeros(N_DOF)
        rho[[_TH[1], _TH[2], _TH[3]]] = 1.0
        rho[[_TH[4], _TH[5], _TH[6]]] = -self.mesh_coefficients[2] / self.mesh_coefficients[3]
        return rho

    @property
    def equivalent_inertia_kg_m2(self) -> float:
        """J_eq = sum_i rho_i² J_i [kg·m²]: the train's inertia referred to the pinion shaft."""
        return float(np.sum(self._line_ratios()**2 * self.mass))

    def inertial_torques(self) -> np.ndarray:
        """Generalised forces per unit drive acceleration dOmega/dt [N·m per rad/s²] (module docstring).

        -rho_i J_i on each disk's torsion (rho_i = 1 on the pinion line, r_b1 / r_b2 on the gear
        line), plus the drive's feed-forward J_eq = sum_i rho_i² J_i on disk 1; zero on the
        translations. Their sum weighted by rho_i, the force on the rigid-body mode, is zero.
        """
        torque = -self._line_ratios() * self.mass
        torque[_TH[1]] += self.equivalent_inertia_kg_m2
        return torque

    def drive_args(self) -> tuple:
        """``(load, drive)`` of :func:`gearlib.dynamics._kernels.rk4_run_angle` (its module docstring), None where unused."""
        loop = None
        if self.drive_stiffness != 0.0 or self.drive_damping != 0.0:
            inertia = self.mass[_TH[1]]
            loop = (float(self.drive_stiffness / inertia), float(self.drive_damping / inertia))
        return self.load.kernel_args(-float(self.external_force[_TH[6]])), loop

    def motion_args(self) -> tuple:
        """``(motion, knots, sine)`` of :func:`gearlib.dynamics._kernels.rk4_run_angle` (its module docstring)."""
        gain = self.samples_per_rad if self.mesh_angle == "actual" else 0.0
        w0, knots, sine = self.speed_profile.kernel_args()
        motion = (w0, float(self.samples_per_rad), float(gain), float(self.static_state()[_TH[2]]),
                  self.inertial_torques())
        return motion, knots, sine

    def kernel_args(self) -> tuple:
        """The parameter tuple ``p`` of :mod:`gearlib.dynamics._kernels` (elements in the module's layout)."""
        return (
            1.0 / self.mass,
            self.external_force,
            self.coupling_stiffness,
            self.coupling_damping,
            self.ground_stiffness,
            self.ground_damping,
            self.mesh_coefficients,
            self.stiffness_table,
            self.error_table,
            float(self.table_rate),
            float(self.half_backlash),
            float(self.mesh_damping),
            bool(self.damping_across_gap),
        )

    def mesh_vector(self) -> np.ndarray:
        """w with u = w . q + e: the line-of-action direction in coordinate space [1, m/rad]."""
        w = np.zeros(N_DOF)
        w[_MESH_DOFS] = self.mesh_coefficients
        return w

    def mass_matrix(self) -> np.ndarray:
        """M = diag(m_i, I_i) [kg, kg·m²]."""
        return np.diag(self.mass)

    def _assemble(self, coupling: np.ndarray, ground: np.ndarray) -> np.ndarray:
        a = np.zeros((N_DOF, N_DOF))
        for (i, j), v in zip(_COUPLING_DOFS, coupling):
            a[i, i] += v
            a[j, j] += v
            a[i, j] -= v
            a[j, i] -= v
        for i, v in zip(_GROUND_DOFS, ground):
            a[i, i] += v
        return a

    def stiffness_matrix(self, mesh_stiffness_N_per_m: float | None = None) -> np.ndarray:
        """K of the system linearised in contact: shafts, bearings, the speed loop's K_i and k_m w w^T [N/m, N·m/rad].

        ``mesh_stiffness_N_per_m`` defaults to k_m0.
        """
        k = self.mean_mesh_stiffness if mesh_stiffness_N_per_m is None else mesh_stiffness_N_per_m
        w = self.mesh_vector()
        a = self._assemble(self.coupling_stiffness, self.ground_stiffness) + k * np.outer(w, w)
        a[_TH[1], _TH[1]] += self.drive_stiffness  # the speed loop's K_i
        return a

    def damping_matrix(self) -> np.ndarray:
        """C of the system linearised in contact: shafts, bearings, the speed loop's K_p and c_m w w^T."""
        w = self.mesh_vector()
        a = self._assemble(self.coupling_damping, self.ground_damping) + self.mesh_damping * np.outer(w, w)
        a[_TH[1], _TH[1]] += self.drive_damping
        return a

    def state_matrix(self, mesh_stiffness_N_per_m: float | None = None) -> np.ndarray:
        """A of dx/dt = A x + b for the linearised system in contact, x = (q, dq/dt)."""
        minv = 1.0 / self.mass
        a = np.zeros((2 * N_DOF, 2 * N_DOF))
        a[:N_DOF, N_DOF:] = np.eye(N_DOF)
        a[N_DOF:, :N_DOF] = -minv[:, None] * self.stiffness_matrix(mesh_stiffness_N_per_m)
        a[N_DOF:, N_DOF:] = -minv[:, None] * self.damping_matrix()
        return a

    def eigenvalues(self, mesh_stiffness_N_per_m: float | None = None) -> np.ndarray:
        """Eigenvalues lambda of the linearised state matrix [1/s] (one pair of zeros: rigid rotation)."""
        return scipy.linalg.eigvals(self.state_matrix(mesh_stiffness_N_per_m))

    def static_state(self, mesh_stiffness_N_per_m: float | None = None) -> np.ndarray:
        """State at rest in static equilibrium at mesh stiffness k (default: the table at t = 0).

        Solves (K_s + k w w^T) q = F + k w (s b_n/2 - e(0)), s = +1 for drive-side contact
        (T_p >= 0) and -1 for back-side contact. The free torsional chain makes the matrix
        singular; the least-squares solution takes no rigid-body rotation, which the balanced
        torques leave unloaded.

        Returns
        -------
        ndarray, shape (24,)
            (q, 0).
        """
        k = float(self.stiffness_table[0]) if mesh_stiffness_N_per_m is None else mesh_stiffness_N_per_m
        w = self.mesh_vector()
        side = 1.0 if self.external_force[_TH[1]] >= 0.0 else -1.0
        rhs = self.external_force + k * w * (side * self.half_backlash - self.error_table[0])
        q = scipy.linalg.lstsq(self.stiffness_matrix(k), rhs)[0]
        return np.concatenate([q, np.zeros(N_DOF)])


def build_model(
    system: System,
    stiffness_N_per_m: np.ndarray,
    input_torque_Nm: float,
    speed_rpm: float,
    static_error_m: np.ndarray | None = None,
    damping_across_gap: bool = False,
    table_revolutions: int = 1,
    mesh_angle: str = "nominal",
    load: LoadTorque | None = None,
    speed_loop_bandwidth_hz: float = 0.0,
) -> Model:
    """Assemble the 12-DOF model of ``system`` at one operating point.

    Parameters
    ----------
    system : System
        Masses, inertias, shafts, bearings, backlash b_n and mesh damping c_m.
    stiffness_N_per_m : ndarray, shape (N,)
        Mesh stiffness k_m over ``table_revolutions`` pinion revolutions from angle 0, uniformly
        sampled [N/m].
    input_torque_Nm : float
        Input torque T_p [N·m]; the load torque is T_e = T_p z2 / z1.
    speed_rpm : float or SpeedProfile
        Pinion speed n [rpm], constant, or its profile n(t) (:mod:`gearlib.dynamics.speed_profile`).
    static_error_m : ndarray, shape (N,), optional
        Static transmission error e on the same grid, added to u [m].
    damping_across_gap : bool
        Damp the relative velocity inside the backlash as well (default: only in contact).
    table_revolutions : int
        Pinion revolutions the tables span (their period; 5 for the tooth pairings of a 36/90 pair).
    mesh_angle : str
        Read the tables at the ``"nominal"`` or the ``"actual"`` pinion angle (module docstring).
    load : LoadTorque, optional
        The load torque's fluctuation (:mod:`gearlib.dynamics.load_torque`); default constant.
    speed_loop_bandwidth_hz : float
        Crossover f_c [Hz] of the drive's PI speed loop (:mod:`gearlib.dynamics.drive`), in
        [0, 50]; 0, the default, is the ideal feed-forward drive.

    Returns
    -------
    Model
    """
    if mesh_angle not in MESH_ANGLES:
        raise ParameterError(f"mesh_angle = {mesh_angle!r}: allowed {', '.join(MESH_ANGLES)}")
    profile = as_profile(speed_rpm)
    revolutions = check_integer("table_revolutions", table_revolutions, 1)
    drive.check_bandwidth(speed_loop_bandwidth_hz)
    table = np.ascontiguousarray(stiffness_N_per_m, dtype=np.float64)
    error = (np.zeros_like(table) if static_error_m is None
             else np.ascontiguousarray(static_error_m, dtype=np.float64))
    rb1, rb2 = base_radii_m(system.gears)
    ps, gs = system.pinion_shaft, system.gear_shaft
    bend_p = (ps.bending_stiffness_N_per_m, ps.bending_damping_N_s_per_m)
    bend_g = (gs.bending_stiffness_N_per_m, gs.bending_damping_N_s_per_m)
    tors_p = (ps.torsional_stiffness_N_m_per_rad, ps.torsional_damping_N_m_s_per_rad)
    tors_g = (gs.torsional_stiffness_N_m_per_rad, gs.torsional_damping_N_m_s_per_rad)
    couplings = [bend_p, bend_p, bend_g, bend_g, tors_p, tors_p, tors_g, tors_g]  # COUPLINGS order
    grounds = [(ps.bearing_stiffness_N_per_m, ps.bearing_damping_N_s_per_m)] * 2 + \
              [(gs.bearing_stiffness_N_per_m, gs.bearing_damping_N_s_per_m)] * 2  # GROUNDS order
    force = np.zeros(N_DOF)
    force[_TH[1]] = input_torque_Nm
    force[_TH[6]] = -load_torque_Nm(input_torque_Nm, system.gears)
    model = Model(
        mass=np.array(system.mass_kg + system.inertia_kg_m2, dtype=np.float64),
        external_force=force,
        coupling_stiffness=np.array([c[0] for c in couplings]),
        coupling_damping=np.array([c[1] for c in couplings]),
        ground_stiffness=np.array([g[0] for g in grounds]),
        ground_damping=np.array([g[1] for g in grounds]),
        mesh_coefficients=np.array([1.0, -1.0, rb1, -rb2]),
        stiffness_table=table,
        error_table=error,
        table_rate=table.size * profile.start_rpm / 60.0 / revolutions,
        half_backlash=0.5 * system.backlash_m,
        mesh_damping=system.mesh_damping_N_s_per_m,
        damping_across_gap=bool(damping_across_gap),
        mean_mesh_stiffness=system.mean_mesh_stiffness_N_per_m,
        samples_per_rad=table.size / (2.0 * math.pi * revolutions),
        speed_profile=profile,
        mesh_angle=mesh_angle,
        load=load_torque.constant() if load is None else load,
    )
    if speed_loop_bandwidth_hz == 0.0:
        return model
    proportional, integral = drive.speed_loop_gains(speed_loop_bandwidth_hz, model.equivalent_inertia_kg_m2)
    return replace(model, drive_stiffness=integral, drive_damping=proportional)


@dataclass(frozen=True, eq=False)
class DimensionlessScales:
    """Scales of the dimensionless form: q = coordinate_scale * x, t = tau / omega_n.

    Attributes
    ----------
    omega_n : float
        omega_n = sqrt(k_m0 (1/m_2 + 1/m_5)) [rad/s].
    b_c : float
        Displacement scale b_c = b_n / 2 [m].
    coordinate_scale : ndarray, shape (12,)
        b_c for translations [m]; b_c / r_b1 (pinion shaft) and b_c / r_b2 (gear shaft) for
        torsions [rad], so r_b theta / b_c is the dimensionless torsion.
    force_scale : float
        Mesh force scale k_m0 b_c [N].
    """

    omega_n: float
    b_c: float
    coordinate_scale: np.ndarray
    force_scale: float

    def state_to_dimensionless(self, x: np.ndarray) -> np.ndarray:
        """SI state (q, dq/dt) -> dimensionless (x, dx/dtau)."""
        s = self.coordinate_scale
        return np.concatenate([x[:N_DOF] / s, x[N_DOF:] / (s * self.omega_n)])

    def state_to_si(self, x: np.ndarray) -> np.ndarray:
        """Dimensionless state (x, dx/dtau) -> SI (q, dq/dt)."""
        s = self.coordinate_scale
        return np.concatenate([x[:N_DOF] * s, x[N_DOF:] * s * self.omega_n])


def to_dimensionless(model: Model) -> tuple[Model, DimensionlessScales]:
    """The paper's dimensionless form of ``model``, in units consistent for torsion.

    With q_d = S_d x_d and t = tau / omega_n, every equation m_d q_d'' = F_d - ... is divided by
    m_d S_d omega_n^2. Each element joins coordinates of one shaft, which share S, so the form is
    again a spring-damper model: element stiffness k S^2 / (k_m0 b_c^2), damping
    c S^2 omega_n / (k_m0 b_c^2), "masses" m S^2 omega_n^2 / (k_m0 b_c^2), forces F S / (k_m0 b_c^2).
    Per unit dimensionless mass these are the paper's K = k / (m_i omega_n^2),
    C = c / (m_i omega_n) and torque terms T r_b / (I b_c omega_n^2). The mesh becomes
    u / b_c = y2 - y5 + phi2 - phi5 with stiffness k_m / k_m0, damping c_m omega_n / k_m0,
    half backlash 1, and force F_m / (k_m0 b_c).

    Returns
    -------
    Model
        The dimensionless model (same kernels, time in units of 1 / omega_n).
    DimensionlessScales
        The scales that map its states and outputs back to SI.
    """
    if model.uses_angle_kernel:
        raise ParameterError(f"the dimensionless form is of the constant-speed model at the nominal angle with the "
                             f"ideal drive, not of mesh_angle = {model.mesh_angle!r} with a {model.speed_profile.kind} "
                             f"speed, a {model.load.kind} load and a speed loop of K_p = {model.drive_damping:g} N·m·s/rad")
    if model.half_backlash <= 0.0:
        raise ParameterError("backlash_m = 0 leaves the dimensionless form undefined: allowed range (0, 0.001] m")
    m2, m5 = model.mass[_Y[2]], model.mass[_Y[5]]
    k0 = model.mean_mesh_stiffness
    omega_n = math.sqrt(k0 * (1.0 / m2 + 1.0 / m5))
    b_c = model.half_backlash
    w = model.mesh_vector()
    # a shaft's torsions share the scale b_c / r_b of the gear it carries
    s = np.full(N_DOF, b_c)
    s[[_TH[1], _TH[2], _TH[3]]] = b_c / w[_TH[2]]
    s[[_TH[4], _TH[5], _TH[6]]] = b_c / -w[_TH[5]]
    e2 = k0 * b_c**2
    sc = s[_COUPLING_DOFS[:, 0]]
    sg = s[_GROUND_DOFS]
    nd = replace(
        model,
        mass=model.mass * s**2 * omega_n**2 / e2,
        external_force=model.external_force * s / e2,
        coupling_stiffness=model.coupling_stiffness * sc**2 / e2,
        coupling_damping=model.coupling_damping * sc**2 * omega_n / e2,
        ground_stiffness=model.ground_stiffness * sg**2 / e2,
        ground_damping=model.ground_damping * sg**2 * omega_n / e2,
        mesh_coefficients=model.mesh_coefficients * s[_MESH_DOFS] / b_c,
        stiffness_table=model.stiffness_table / k0,
        error_table=model.error_table / b_c,
        table_rate=model.table_rate / omega_n,
        half_backlash=1.0,
        mesh_damping=model.mesh_damping * omega_n / k0,
        mean_mesh_stiffness=1.0,
    )
    return nd, DimensionlessScales(omega_n=omega_n, b_c=b_c, coordinate_scale=s, force_scale=k0 * b_c)
