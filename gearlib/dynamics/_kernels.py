"""Numba kernels of the dynamics engine: the right-hand side and the fixed-step RK4 loops.

Plain float64 (and integer index) arrays and scalars only; the friendly API lives in :mod:`gearlib.dynamics.simulate`
and the arrays come from :meth:`gearlib.dynamics.model.Model.kernel_args`, the tuple ``p`` below::

    p = (inv_mass, force, coupling_k, coupling_c, ground_k, ground_c, mesh_w,
         k_table, e_table, table_rate, half_backlash, c_mesh, damp_in_gap)

in the element order of ``gearlib.dynamics.model`` (``COUPLINGS``, ``GROUNDS``, ``MESH_DOFS``). The
state is x = (q, dq/dt), q in the order of ``gearlib.dynamics.model.DOF_NAMES``. Parameters are passed
as arguments, never read from globals (numba freezes globals at compile time).

Two loops share the right-hand side and the recording. :func:`rk4_run` reads the mesh tables at
the pinion's nominal angle at constant speed, Omega t (two look-ups a step: the stages at one
instant share them). :func:`rk4_run_angle` reads them at a position that depends on the state:
the nominal angle Phi(t) of a speed profile plus, at the actual angle, the pinion's torsional
vibration angle theta2 - theta2s, so each of its four stages has a look-up of its own; and it
adds the inertial torques of the profile's acceleration. Its arguments
(:meth:`gearlib.dynamics.model.Model.motion_args`)::

    motion = (w0, samples_per_rad, gain, theta_ref, inertia)
    knots = (knot_t, knot_phi, knot_w, knot_a) or None    # a piecewise-linear speed
    sine = (w_mean, dw, om) or None                      # a sinusoidal speed

with w0 the speed at t = 0 [rad/s] (the constant speed when both are None), samples_per_rad the tables' samples per
radian of pinion angle [1/rad], gain the same per radian of theta2 (0 at the nominal angle),
theta_ref = theta2s [rad] and inertia the generalised forces per unit dOmega/dt [N·m s²/rad]
(the torsions only: the loops add none to the translations). Which of ``knots`` and ``sine`` is
None is a type numba compiles for: each profile kind gets a loop of its own, free of the others'
branches (a run-time switch between them cost ~20 % of a step). Two more, None by default and
pruned alike (:meth:`gearlib.dynamics.model.Model.drive_args`): ``load = (table, rate)``, the load's
periodic fluctuation dT_e [N·m] on disk 6 at ``rate`` samples per second, read linearly at each
stage's time; ``drive = (k_i / J_1, k_p / J_1)``, the speed loop's spring [N·m/rad] and damper
[N·m·s/rad] from theta1 to the ground over disk 1's inertia [kg·m²] (:mod:`gearlib.dynamics.drive`).

All kernels live in this one module: numba's on-disk cache of a function is not invalidated
when an inlined helper in another file changes.
"""

from __future__ import annotations

import numpy as np
from numba import njit

# output channel kinds (see gearlib.dynamics.simulate for the names)
DISP, VEL, ACC, DTE, MESH_FORCE = 0, 1, 2, 3, 4
N_COORD = 12  # coordinates of the 12-DOF model
PINION_TORSION = 7  # index of theta2 in the state (gearlib.dynamics.model.DOF_NAMES)
DRIVE_TORSION, LOAD_TORSION = 6, 11  # theta1, where the drive's speed loop acts; theta6, where the load does
# fused multiply-add only (no reordering, no finite-math assumptions): ~8 % faster steps.
# The helpers are inlined by numba itself (inline="always"), which lets it drop the reference
# counting of the parameter arrays at every call: ~35 % faster steps.
_FLAGS = {"contract"}


@njit(cache=True, fastmath=_FLAGS, inline="always")
def _interpolate(s, k_table, e_table):
    """k [N/m], e [m] and de/ds [m per sample] by linear interpolation at table position s in [0, N]."""
    n = k_table.shape[0]
    i = int(s)
    if i >= n:  # s rounded up to exactly n
        i = n - 1
    f = s - i
    j = i + 1
    if j == n:
        j = 0
    k = k_table[i] + f * (k_table[j] - k_table[i])
    de = e_table[j] - e_table[i]
    return k, e_table[i] + f * de, de


@njit(cache=True, fastmath=_FLAGS, inline="always")
def mesh_excitation(t, k_table, e_table, table_rate):
    """Mesh stiffness k [N/m], static error e [m] and de/dt [m/s] at time t [s].

    Linear interpolation in the periodic tables at the table position s = t * table_rate
    (mod N), i.e. at the pinion's nominal angle at constant speed.
    """
    n = k_table.shape[0]
    s = t * table_rate
    s -= n * np.floor(s / n)
    k, e, de = _interpolate(s, k_table, e_table)
    return k, e, de * table_rate


@njit(cache=True, fastmath=_FLAGS, inline="always")
def _piecewise_at(t, knots, seg):
    """Phi [rad], Omega [rad/s], dOmega/dt [rad/s²] of a piecewise-linear speed at time t [s], and t's segment.

    Segment k from knot_t[k] (knot_t[0] = 0; the last one has no end) has Omega = knot_w[k] +
    knot_a[k] tau and Phi = knot_phi[k] + tau (knot_w[k] + knot_a[k] tau / 2), tau = t - knot_t[k];
    the search for t's segment starts at ``seg``.
    """
    knot_t, knot_phi, knot_w, knot_a = knots
    n = knot_t.shape[0]
    while seg + 1 < n and t >= knot_t[seg + 1]:
        seg += 1
    while seg > 0 and t < knot_t[seg]:
        seg -= 1
    tau = t - knot_t[seg]
    a = knot_a[seg]
    return knot_phi[seg] + tau * (knot_w[seg] + 0.5 * a * tau), knot_w[seg] + a * tau, a, seg


@njit(cache=True, fastmath=_FLAGS, inline="always")
def _sinusoid_at(t, sine):
    """Phi [rad], Omega [rad/s], dOmega/dt [rad/s²] of Omega = w0 + dw sin(om t) at t [s], sine = (w0, dw, om)."""
    w0, dw, om = sine[0], sine[1], sine[2]
    c = np.cos(om * t)
    return w0 * t + dw / om * (1.0 - c), w0 + dw * np.sin(om * t), dw * om * c


@njit(cache=True, fastmath=_FLAGS, inline="always")
def profile_at(t, w0, knots, sine, seg):
    """Nominal angle Phi [rad], speed Omega [rad/s] and dOmega/dt [rad/s²] at time t [s], and t's segment.

    A piecewise-linear speed with ``knots`` = (knot_t, knot_phi, knot_w, knot_a)
    (:func:`_piecewise_at`, from segment ``seg``), else a sinusoidal one with ``sine``
    (:func:`_sinusoid_at`), else the constant speed w0 [rad/s]. The unused ones are None, which
    numba prunes at compile time: each kind compiles to a loop of its own.
    """
    if knots is not None:
        return _piecewise_at(t, knots, seg)
    if sine is not None:
        phi, w, a = _sinusoid_at(t, sine)
        return phi, w, a, seg
    return w0 * t, w0, 0.0, seg


@njit(cache=True, fastmath=_FLAGS)
def profile_states(times, w0, knots, sine):
    """:func:`profile_at` at every time of ``times`` [s]: arrays of Phi [rad], Omega [rad/s], dOmega/dt [rad/s²]."""
    phi, w, a = np.empty(times.size), np.empty(times.size), np.empty(times.size)
    seg = 0
    for i in range(times.size):
        phi[i], w[i], a[i], seg = profile_at(times[i], w0, knots, sine, seg)
    return phi, w, a


@njit(cache=True, fastmath=_FLAGS, inline="always")
def _nominal_position(t, w0, knots, sine, spr, n, seg):
    """The tables' position [samples, in [0, n)] and its rate [samples/s] at the profile's nominal
    angle at time t, dOmega/dt [rad/s²] and the profile's segment (:func:`profile_at`).

    Reduced to one table period here, once per instant, so that the state-dependent look-ups of
    the stages (:func:`_mesh_at_angle`) need no division.
    """
    phi, w, a, seg = profile_at(t, w0, knots, sine, seg)
    s = phi * spr
    s -= n * np.floor(s / n)
    if not s < n:  # rounded up to exactly n
        s = 0.0
    return s, w * spr, a, seg


@njit(cache=True, fastmath=_FLAGS, inline="always")
def _mesh_at_angle(s_nom, rate, x, k_table, e_table, gain, theta_ref):
    """k [N/m], e [m] and de/dt [m/s] at the table position s_nom + gain (theta2 - theta_ref).

    s_nom [samples, in [0, N)] and rate [samples/s] are the nominal angle's position and rate,
    gain the table samples per radian of the pinion's vibration angle (0 at the nominal angle);
    the position's rate, and with it de/dt, gains gain dtheta2/dt.
    """
    n = k_table.shape[0]
    s = s_nom + gain * (x[PINION_TORSION] - theta_ref)
    if not (0.0 <= s < n):  # the vibration angle crossed the period's end (or the state is not finite)
        s -= n * np.floor(s / n)
        if not (0.0 <= s < n):  # rounded up to n, or not finite (the loop stops at the period's end)
            s = 0.0
    k, e, de = _interpolate(s, k_table, e_table)
    return k, e, de * (rate + gain * x[N_COORD + PINION_TORSION])


@njit(cache=True, fastmath=_FLAGS)
def rhs(t, x, dx, p):
    """Write dx/dt of the state x at time t into dx; return (u [m], mesh force F_m [N]).

    The mesh at the nominal angle at constant speed (the equations of :func:`rk4_run`).
    """
    km, e, de = mesh_excitation(t, p[7], p[8], p[9])
    return _rhs_mesh(km, e, de, p[1], x, dx, p)


@njit(cache=True, fastmath=_FLAGS)
def rhs_angle(t, x, dx, p, motion, knots, sine, load=None, drive=None):
    """:func:`rhs` with the mesh and forces of :func:`rk4_run_angle` (``motion``, ``knots``, ``sine``, ``load``, ``drive``)."""
    w0, spr, gain, ref, inertia = motion
    k_table = p[7]
    s, rate, a, _ = _nominal_position(t, w0, knots, sine, spr, k_table.shape[0], 0)
    force = p[1].copy()
    _driven_force(p[1], inertia, a, force)
    _load_force(p[1], inertia, a, t, load, force)
    km, e, de = _mesh_at_angle(s, rate, x, k_table, p[8], gain, ref)
    u, fm = _rhs_mesh(km, e, de, force, x, dx, p)
    _drive_feedback(x, dx, drive)
    return u, fm


@njit(cache=True, fastmath=_FLAGS, inline="always")
def _driven_force(force, inertia, a, out):
    """out = force + a inertia: the constant forces and the profile's inertial torques at dOmega/dt = a.

    The torsions only (the second half of the coordinates): the translations carry no inertial torque.
    """
    for d in range(N_COORD // 2, N_COORD):
        out[d] = force[d] + a * inertia[d]


@njit(cache=True, fastmath=_FLAGS, inline="always")
def _load_force(force, inertia, a, t, load, out):
    """out[theta6] = its force and inertial torque less dT_e(t), if ``load`` (read as the mesh tables are)."""
    if load is not None:
        table, rate = load
        d = LOAD_TORSION
        out[d] = force[d] + a * inertia[d] - mesh_excitation(t, table, table, rate)[0]


@njit(cache=True, fastmath=_FLAGS, inline="always")
def _drive_feedback(x, dx, drive):
    """Add the speed loop's torque -k_i theta1 - k_p dtheta1/dt over J_1 to d²theta1/dt², if ``drive``."""
    if drive is not None:
        ki, kp = drive
        d = DRIVE_TORSION
        dx[N_COORD + d] -= ki * x[d] + kp * x[N_COORD + d]


@njit(cache=True, fastmath=_FLAGS, inline="always")
def _rhs_mesh(km, err, derr, force, x, dx, p):
    """dx/dt given the mesh stiffness km, static error err and its rate derr, and the generalised
    forces ``force`` at that instant.

    Written out element by element in the layout of ``gearlib.dynamics.model`` (``COUPLINGS``,
    ``GROUNDS``, ``MESH_DOFS``): local scalars let the compiler keep the state in registers,
    which makes the step about 1.5 times faster than a loop over index arrays.
    """
    inv_mass, _, ck, cc, gk, gc, mw, k_table, e_table, rate, hb, c_mesh, damp_in_gap = p
    y1, y2, y3, y4, y5, y6 = x[0], x[1], x[2], x[3], x[4], x[5]
    t1, t2, t3, t4, t5, t6 = x[6], x[7], x[8], x[9], x[10], x[11]
    v1, v2, v3, v4, v5, v6 = x[12], x[13], x[14], x[15], x[16], x[17]
    w1, w2, w3, w4, w5, w6 = x[18], x[19], x[20], x[21], x[22], x[23]
    # shaft bending (y1-y2, y2-y3, y4-y5, y5-y6) and torsion (theta1-theta2, ..., theta5-theta6)
    f12 = ck[0] * (y1 - y2) + cc[0] * (v1 - v2)
    f23 = ck[1] * (y2 - y3) + cc[1] * (v2 - v3)
    f45 = ck[2] * (y4 - y5) + cc[2] * (v4 - v5)
    f56 = ck[3] * (y5 - y6) + cc[3] * (v5 - v6)
    g12 = ck[4] * (t1 - t2) + cc[4] * (w1 - w2)
    g23 = ck[5] * (t2 - t3) + cc[5] * (w2 - w3)
    g45 = ck[6] * (t4 - t5) + cc[6] * (w4 - w5)
    g56 = ck[7] * (t5 - t6) + cc[7] * (w5 - w6)
    # mesh along the line of action (y2, y5, theta2, theta5); summed as a tree, which shortens
    # the chain of dependent operations through the four RK4 stages (~9 % faster)
    u = (mw[0] * y2 + mw[1] * y5) + (mw[2] * t2 + mw[3] * t5) + err
    du = (mw[0] * v2 + mw[1] * v5) + (mw[2] * w2 + mw[3] * w5) + derr
    if km <= 0.0:  # no pair in contact (a missing tooth): no force, and no damping across it
        fm = 0.0
    elif u > hb:
        fm = km * (u - hb) + c_mesh * du
    elif u < -hb:
        fm = km * (u + hb) + c_mesh * du
    elif damp_in_gap:
        fm = c_mesh * du
    else:
        fm = 0.0
    for d in range(N_COORD):
        dx[d] = x[N_COORD + d]
    # bearings hold y1, y3, y4, y6
    dx[12] = inv_mass[0] * (force[0] - f12 - gk[0] * y1 - gc[0] * v1)
    dx[13] = inv_mass[1] * (force[1] + f12 - f23 - mw[0] * fm)
    dx[14] = inv_mass[2] * (force[2] + f23 - gk[1] * y3 - gc[1] * v3)
    dx[15] = inv_mass[3] * (force[3] - f45 - gk[2] * y4 - gc[2] * v4)
    dx[16] = inv_mass[4] * (force[4] + f45 - f56 - mw[1] * fm)
    dx[17] = inv_mass[5] * (force[5] + f56 - gk[3] * y6 - gc[3] * v6)
    dx[18] = inv_mass[6] * (force[6] - g12)
    dx[19] = inv_mass[7] * (force[7] + g12 - g23 - mw[2] * fm)
    dx[20] = inv_mass[8] * (force[8] + g23)
    dx[21] = inv_mass[9] * (force[9] - g45)
    dx[22] = inv_mass[10] * (force[10] + g45 - g56 - mw[3] * fm)
    dx[23] = inv_mass[11] * (force[11] + g56)
    return u, fm


@njit(cache=True, fastmath=_FLAGS, inline="always")
def _channel(kind, dof, x, k1, u, fm, n):
    """Value of one output channel given the state, its derivative k1, u and F_m."""
    if kind == DISP:
        return x[dof]
    if kind == VEL:
        return x[n + dof]
    if kind == ACC:
        return k1[n + dof]
    if kind == DTE:
        return u
    return fm


@njit(cache=True, fastmath=_FLAGS, inline="always")
def _record(out, g, s, step, decim, skip, average, kinds, dofs, x, k1, u, fm, weight, before):
    """Record the channels at step s of output period g (the rules of :func:`rk4_run`)."""
    rows = out.shape[0]
    if average:
        # the step lies between the instants of periods g and g + 1, s steps after g
        r = g - skip
        w0 = (decim - s) * weight
        w1 = s * weight
        if step == 0:  # the steps before 0 (at rest) are copies of step 0
            w0 += before
        for c in range(kinds.shape[0]):
            v = _channel(kinds[c], dofs[c], x, k1, u, fm, N_COORD)
            if 0 <= r < rows:
                out[r, c] += w0 * v
            if 0 <= r + 1 < rows:
                out[r + 1, c] += w1 * v
    elif s == 0 and g >= skip and g - skip < rows:
        r = g - skip
        for c in range(kinds.shape[0]):
            out[r, c] = _channel(kinds[c], dofs[c], x, k1, u, fm, N_COORD)


@njit(cache=True, fastmath=_FLAGS, inline="always")
def _advance(x, k, h, xt):
    """xt = x + h k: the state of the next RK4 stage."""
    for i in range(x.shape[0]):
        xt[i] = x[i] + h * k[i]


@njit(cache=True, fastmath=_FLAGS, inline="always")
def _combine(x, k1, k2, k3, k4, h6):
    """x += h/6 (k1 + 2 k2 + 2 k3 + k4): the RK4 update."""
    for i in range(x.shape[0]):
        x[i] += h6 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i])


@njit(cache=True, fastmath=_FLAGS, inline="always")
def _first_non_finite(x):
    """Index of the first non-finite state component, or -1."""
    # non-finite values persist through the steps, so one check per output period finds a
    # blow-up (checking every step would cost ~8 %)
    total = 0.0
    for i in range(2 * N_COORD):
        total += x[i]
    if not np.isfinite(total):
        for i in range(2 * N_COORD):
            if not np.isfinite(x[i]):
                return i
    return -1


# nogil: runs sharing nothing but read-only tables integrate in parallel threads
# (gearlib.dynamics.variation.simulate_runs)
@njit(cache=True, fastmath=_FLAGS, nogil=True)
def rk4_run(x, period0, n_periods, decim, dt, skip, out, kinds, dofs, p, average=False, table_steps=0):
    """Advance x in place by n_periods * decim classic RK4 steps of dt, recording as it goes.

    Output period g (global index, starting at period0) spans steps g*decim .. g*decim+decim-1
    at times step * dt. At the start of every period g >= skip the channels are written to row
    g - skip of ``out`` (rows beyond ``out`` are not written). Accelerations and the mesh force
    come from the first RK4 stage, the right-hand side at the output instant itself.

    With ``average``, row g - skip instead accumulates a weighted mean of each channel over the
    steps within one period of its instant, with triangular weights (decim - |offset|) / decim²
    (two cascaded moving averages over a period: gain sinc² of f times the period, so what
    sampling would fold into the band, near multiples of the sampling rate, is strongly
    attenuated); ``out`` must then start zeroed and the calls must cover the periods in order.
    Before step 0 the system is taken to be at rest in its initial state.

    Parameters
    ----------
    x : ndarray, shape (2n,)
        State at step period0 * decim; overwritten with the final state.
    period0, n_periods, decim, skip : int
        First period, number of periods, steps per period, periods discarded before recording.
    dt : float
        Step [s].
    out : ndarray, shape (rows, channels)
        Output, preallocated.
    kinds, dofs : ndarray of int64 and uint32, shape (channels,)
        Channel kind (DISP, VEL, ACC, DTE, MESH_FORCE) and coordinate index.
    p : tuple
        Model arrays (module docstring).
    average : bool
        The triangular-weight average above instead of instantaneous samples.
    table_steps : int
        Steps in one period of the mesh tables, when that is a whole number (else 0): the mesh
        is then looked up at the step's phase in that period, ``(step mod table_steps) dt``, so
        every period sees bit-identical table positions and a steady-state response repeats
        exactly. Looked up at ``step dt``, a position that falls on a table node rounds to
        either side of it from one period to the next, and the static error's rate (one-sided
        there) with it.

    Returns
    -------
    status : int
        0 on success; 1 if the state became non-finite.
    period : int
        Global index of the output period at whose end the state was non-finite (-1 on success).
    index : int
        First non-finite state component (-1 on success).
    """
    m = 2 * N_COORD
    k1, k2, k3, k4, xt = np.empty(m), np.empty(m), np.empty(m), np.empty(m), np.empty(m)
    h2 = 0.5 * dt
    h6 = dt / 6.0
    weight = 1.0 / (decim * decim)
    before = (decim - 1) / (2.0 * decim)
    force, k_table, e_table, rate = p[1], p[7], p[8], p[9]
    # the mesh at the end of a step is the mesh at the start of the next: two look-ups a step
    first = period0 * decim
    if table_steps > 0:
        first %= table_steps
    ka, ea, da = mesh_excitation(first * dt, k_table, e_table, rate)
    for g in range(period0, period0 + n_periods):
        for s in range(decim):
            step = g * decim + s
            phase = step % table_steps if table_steps > 0 else step
            t = phase * dt
            u, fm = _rhs_mesh(ka, ea, da, force, x, k1, p)
            _record(out, g, s, step, decim, skip, average, kinds, dofs, x, k1, u, fm, weight, before)
            _advance(x, k1, h2, xt)
            kb, eb, db = mesh_excitation(t + h2, k_table, e_table, rate)
            _rhs_mesh(kb, eb, db, force, xt, k2, p)
            _advance(x, k2, h2, xt)
            _rhs_mesh(kb, eb, db, force, xt, k3, p)
            _advance(x, k3, dt, xt)
            ka, ea, da = mesh_excitation((phase + 1) * dt, k_table, e_table, rate)
            _rhs_mesh(ka, ea, da, force, xt, k4, p)
            _combine(x, k1, k2, k3, k4, h6)
        bad = _first_non_finite(x)
        if bad >= 0:
            return 1, g, bad
    return 0, -1, -1


@njit(cache=True, fastmath=_FLAGS, nogil=True)
def rk4_run_angle(x, period0, n_periods, decim, dt, skip, out, kinds, dofs, p, motion, knots, sine, average=False,
                  table_steps=0, load=None, drive=None):
    """:func:`rk4_run` with the mesh at a state-dependent angle and the speed profile's torques.

    Each RK4 stage reads the tables at its own state's pinion angle, Phi(t) + (theta2 -
    theta_ref) at the actual angle (``gain`` > 0, :func:`_mesh_at_angle`), and adds the inertial torques ``inertia`` dOmega/dt of
    the profile at its time to the constant forces, and the load's fluctuation at its time
    (``load``); the speed loop (``drive``) acts on each stage's state. ``table_steps`` > 0 (a
    constant profile and load only) evaluates the profile at each step's phase in the tables'
    period, as :func:`rk4_run` does. Arguments, recording and returns as for :func:`rk4_run`;
    ``motion``, ``load`` and ``drive`` as in the module docstring.
    """
    w0, spr, gain, ref, inertia = motion
    m = 2 * N_COORD
    k1, k2, k3, k4, xt = np.empty(m), np.empty(m), np.empty(m), np.empty(m), np.empty(m)
    fa, fb = np.empty(N_COORD), np.empty(N_COORD)
    h2 = 0.5 * dt
    h6 = dt / 6.0
    weight = 1.0 / (decim * decim)
    before = (decim - 1) / (2.0 * decim)  # the weights of the decim - 1 steps before step 0
    force, k_table, e_table = p[1], p[7], p[8]
    n = k_table.shape[0]
    fa[:] = force
    fb[:] = force
    varying = knots is not None or sine is not None  # a constant speed puts no inertial torques
    # the profile at the end of a step is the profile at the start of the next: two evaluations a step
    first = period0 * decim
    if table_steps > 0:
        first %= table_steps
    s_a, r_a, a_a, seg = _nominal_position(first * dt, w0, knots, sine, spr, n, 0)
    if varying:
        _driven_force(force, inertia, a_a, fa)
    _load_force(force, inertia, a_a, first * dt, load, fa)
    for g in range(period0, period0 + n_periods):
        for s in range(decim):
            step = g * decim + s
            phase = step % table_steps if table_steps > 0 else step
            t = phase * dt
            km, e, de = _mesh_at_angle(s_a, r_a, x, k_table, e_table, gain, ref)
            u, fm = _rhs_mesh(km, e, de, fa, x, k1, p)
            _drive_feedback(x, k1, drive)
            _record(out, g, s, step, decim, skip, average, kinds, dofs, x, k1, u, fm, weight, before)
            _advance(x, k1, h2, xt)
            s_b, r_b, a_b, seg = _nominal_position(t + h2, w0, knots, sine, spr, n, seg)
            if varying:
                _driven_force(force, inertia, a_b, fb)
            _load_force(force, inertia, a_b, t + h2, load, fb)
            km, e, de = _mesh_at_angle(s_b, r_b, xt, k_table, e_table, gain, ref)
            _rhs_mesh(km, e, de, fb, xt, k2, p)
            _drive_feedback(xt, k2, drive)
            _advance(x, k2, h2, xt)
            km, e, de = _mesh_at_angle(s_b, r_b, xt, k_table, e_table, gain, ref)
            _rhs_mesh(km, e, de, fb, xt, k3, p)
            _drive_feedback(xt, k3, drive)
            _advance(x, k3, dt, xt)
            s_a, r_a, a_a, seg = _nominal_position((phase + 1) * dt, w0, knots, sine, spr, n, seg)
            if varying:
                _driven_force(force, inertia, a_a, fa)
            _load_force(force, inertia, a_a, (phase + 1) * dt, load, fa)
            km, e, de = _mesh_at_angle(s_a, r_a, xt, k_table, e_table, gain, ref)
            _rhs_mesh(km, e, de, fa, xt, k4, p)
            _drive_feedback(xt, k4, drive)
            _combine(x, k1, k2, k3, k4, h6)
        bad = _first_non_finite(x)
        if bad >= 0:
            return 1, g, bad
    return 0, -1, -1
