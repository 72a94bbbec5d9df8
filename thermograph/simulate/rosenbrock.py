"""A Rosenbrock-W stepper (ROS34PW2) that ends its steps where the inputs bend.

Why not only scipy's BDF: a drive cycle's speed and torque are sampled at 1 Hz
and interpolated linearly, so the right-hand side has a kink wherever a slope
changes (641 knots in the aNEDC). A multistep method carries its history across
every kink and its error estimate trips on it: BDF takes ~2300 steps over the
aNEDC whatever one evaluation costs. A one-step method restarted at each knot
sees a smooth right-hand side within every step and takes ~740 steps for the
same cycle, more accurately than BDF at rtol 1e-6 (benchmarks/README.md).

The method is ROS34PW2 of Rang and Angermann (2005): 4 stages, order 3, an
embedded order-2 solution for the error estimate, L-stable and stiffly accurate.
It is a *W-method*: its order holds for any matrix in place of the Jacobian, so
one (finite-difference) Jacobian serves many steps and only the 30 x 30
iteration matrix is refactored when the step changes. The energy integrals are
stepped with the same stages, which keeps the linear invariant (stored energy
minus integrated flows) to rounding: the stage equations only add multiples of
``J v``, and ``w^T J = 0`` for every Jacobian of a right-hand side with
``w^T f = 0``.

Reference: J. Rang and L. Angermann, "New Rosenbrock W-methods of order 3 for
partial differential algebraic equations of index 1", BIT Numerical Mathematics
45 (2005) 761-787, Table ROS34PW2. Form of the stages: E. Hairer and G. Wanner,
Solving Ordinary Differential Equations II, Section IV.7 (Eq. 7.4'),
non-autonomous stages at ``t + c_i h`` (a W-method may ignore ``df/dt``).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

METHOD = "ROS34PW2"

# Rang and Angermann (2005), ROS34PW2: stage coefficients alpha (A), gamma (G, strictly
# lower part; the diagonal is GAMMA), weights b and the embedded order-2 weights b_hat.
GAMMA = 4.3586652150845900e-01
A = np.array([[0.0, 0.0, 0.0, 0.0],
              [8.7173304301691801e-01, 0.0, 0.0, 0.0],
              [8.4457060015369423e-01, -1.1299064236484185e-01, 0.0, 0.0],
              [0.0, 0.0, 1.0, 0.0]])
G = np.array([[0.0, 0.0, 0.0, 0.0],
              [-8.7173304301691801e-01, 0.0, 0.0, 0.0],
              [-9.0338057013044082e-01, 5.4180672388095326e-02, 0.0, 0.0],
              [2.4212380706095346e-01, -1.2232505839045147e+00, 5.4526025533510214e-01, 0.0]])
B = np.array([2.4212380706095346e-01, -1.2232505839045147e+00, 1.5452602553351020e+00, 4.3586652150845900e-01])
B_HAT = np.array([3.7810903145819369e-01, -9.6042292212423178e-02, 5.0e-01, 2.1793326075422950e-01])
C = A.sum(axis=1)
ORDER = 3

#: Default tolerances: the step's error estimate is kept below atol + rtol |T| (K) in the
#: root-mean-square over the temperatures, and likewise over the energy integrals at
#: INTEGRAL_TOLERANCE_FACTOR times the tolerance (their atol in J from the caller, their size at least
#: flow x elapsed time: Dense.scale).
#: Measured on the VIPER aNEDC (engine of 2026-12) against a BDF run at 1e-9: max 0.083 K over every
#: node and output time, energy integrals within 6.0e-6 of the largest (BDF at its 1e-6 default, an
#: earlier engine: 0.11 K, 4e-5).
RTOL, ATOL = 1e-5, 1e-3

#: The energy integrals are held to this many times the temperatures' tolerance in the step's error
#: norm (their RMS is divided by it), as CVODES gives its quadratures their own tolerances. They do not
#: feed back and their error mostly follows the temperatures' (every flow is a function of the
#: temperatures and the inputs, and steps end where the inputs bend), so holding them to the same
#: tolerance only shortened steps. Measured against BDF at rtol 1e-9 (max |dT| over nodes and output
#: times; integrals' largest error over the largest integral):
#:   VIPER aNEDC: factor 1: 846 steps, 0.062 K, 6.0e-6; factor 10: 759 steps, 0.083 K, 6.0e-6;
#:   integrals out of the norm: 736 steps, 0.081 K, 6.2e-6.
#:   Two masses, 120 s (tests/report): factor 1: 13 steps, link and loss energies within 3.6e-7 and
#:   1.6e-6 of the matrix exponential; factor 10: 7 steps, 3.5e-6 and 1.5e-5; out of the norm: 3 steps,
#:   6.4e-5 and 2.8e-4 (why the integrals stay in the norm).
#:   A batch of 1000 VIPER variants (tolerance "rms"): 1057 / 824 / 735 steps, 37.4 / 28.2 / 23.3 s.
INTEGRAL_TOLERANCE_FACTOR = 10.0

#: Jacobian refreshed after this many accepted steps (or after two rejected steps in a row).
JACOBIAN_AGE = 60
#: The inverted iteration matrix is kept while the step stays within this factor of the one it was
#: made for (as a W-method with the Jacobian scaled by their ratio); a batch of 1000 VIPER variants
#: spends ~20 ms on each block inversion. Measured on the VIPER aNEDC (age 30 and 1.5 before): 25
#: Jacobians and 168 inversions instead of 36 and 208, max 0.039 K from a BDF run at 1e-9 (0.052 K).
REUSE = 2.0

_SAFETY, _GROW, _SHRINK = 0.9, 3.0, 0.2


class NonFinite(Exception):
    """Raised by ``fun`` when the right-hand side is not finite. At a stage of a trial step (a state the method
    only tries, which a too-long step can carry outside the physical range) the step is rejected and tried
    shorter; at the start of a step, an accepted state, it ends the integration."""


class Stalled(Exception):
    """The step size fell below what the time resolution allows."""

    def __init__(self, t, message):
        self.t, self.message = t, message


def _finite(J):
    """The Jacobian with entries that are not finite set to 0.

    At a state on the edge of a formula's domain (SQRT(400 - T_sump) near 400 K) a derivative can be infinite
    while the right-hand side is finite; kept, it would make every stage NaN. A W-method keeps its order with
    any matrix in place of the Jacobian, so the entry is dropped and the error control does the rest."""
    if np.all(np.isfinite(J)):
        return J
    return np.where(np.isfinite(J), J, 0.0)


class Dense:
    """Linear algebra of one system: ``J`` as its first ``n`` columns, ``W = I - gamma h Jxx`` inverted.

    The energy integrals (rows after ``n``) do not feed back, so ``W`` is block lower
    triangular and their stage values follow in closed form:
    ``kx = W^-1 rx``, ``kq = rq + gamma h Jqx kx``.
    """

    def __init__(self, n: int, integral_factor: float = INTEGRAL_TOLERANCE_FACTOR):
        self.n, self.integral_factor = n, integral_factor

    def jacobian(self, jac, t, z):
        return _finite(jac(t, z)[:, : self.n])

    def temperatures(self, nz):
        """Mask of the temperature components of a state vector."""
        return np.arange(nz) < self.n

    def factor(self, J, gh):
        # the inverse, not an LU: for a 30 x 30 matrix a product is 10x cheaper than
        # scipy's lu_solve call, and a W-method needs no more than an approximation
        return np.linalg.inv(np.eye(self.n) - gh * J[: self.n])

    def stage(self, W_inv, J, r, comb, hJ):
        """Stage value k of ``(I - gamma hJ J) k = r + hJ J comb`` (``comb`` None for the first stage).

        Temperatures: ``kx = W^-1 (rx + hJ Jxx comb_x)``; integrals in closed form, one product with
        Jqx: ``kq = rq + hJ Jqx (comb_x + gamma kx)``.
        """
        n = self.n
        k = np.empty_like(r)
        if comb is None:
            k[:n] = W_inv @ r[:n]
            k[n:] = r[n:] + (GAMMA * hJ) * (J[n:] @ k[:n])
        else:
            k[:n] = W_inv @ (r[:n] + hJ * (J[:n] @ comb[:n]))
            k[n:] = r[n:] + hJ * (J[n:] @ (comb[:n] + GAMMA * k[:n]))
        return k

    def scale(self, z, z_new, f, elapsed, rtol, atol):
        """Error scale ``atol + rtol |z|``; an energy integral's |z| is at least its flow times the run's
        time so far, so that an integral passing through zero (a net exchange that changes sign, the
        radiator before the thermostat opens) is held to the accuracy of the energy its flow carries."""
        size = np.maximum(np.abs(z), np.abs(z_new))
        n = self.n
        size[n:] = np.maximum(size[n:], np.abs(f[n:]) * elapsed)
        return atol + rtol * size

    def rms(self, e):
        """Norm of a scaled error: the larger of the RMS over the temperatures and the RMS over the integrals
        divided by ``integral_factor`` (:data:`INTEGRAL_TOLERANCE_FACTOR`)."""
        n, ex = self.n, e[: self.n]
        out = math.sqrt(float(ex @ ex) / n)  # dot products: np.mean costs ~5 us a call, twice a step
        if len(e) > n:
            eq = e[n:]
            out = max(out, math.sqrt(float(eq @ eq) / len(eq)) / self.integral_factor)
        return out


class Sparse(Dense):
    """:class:`Dense` for large networks: ``J`` a scipy sparse matrix, ``W`` factorised by SuperLU.

    A dense inverse costs n^3 (2000 states: about a second per factorisation); the
    network's Jacobian has a few entries per row, so its sparse LU grows about
    linearly with the number of states.
    """

    def jacobian(self, jac, t, z):
        from scipy import sparse as sps
        J = jac(t, z)
        J = sps.csr_matrix(J)[:, : self.n]
        J.data = _finite(J.data)
        return J[: self.n].tocsc(), J[self.n:].tocsr()

    def factor(self, J, gh):
        from scipy import sparse as sps
        from scipy.sparse.linalg import splu
        return splu((sps.identity(self.n, format="csc") - gh * J[0]).tocsc())

    def stage(self, W_lu, J, r, comb, hJ):
        n = self.n
        Jxx, Jqx = J
        k = np.empty_like(r)
        rx = r[:n] if comb is None else r[:n] + hJ * (Jxx @ comb[:n])
        k[:n] = W_lu.solve(rx)
        v = GAMMA * k[:n] if comb is None else comb[:n] + GAMMA * k[:n]
        k[n:] = r[n:] + hJ * (Jqx @ v)
        return k


def _hermite(t0, h, z0, f0, z1, f1):
    """Cubic Hermite interpolant of a step from the end values and slopes (error O(h^4), like the method)."""
    def at(t):
        s = (np.atleast_1d(np.asarray(t, dtype=float)) - t0) / h
        h00, h10 = (1 + 2 * s) * (1 - s) ** 2, s * (1 - s) ** 2
        h01, h11 = s * s * (3 - 2 * s), s * s * (s - 1)
        out = (np.outer(z0, h00) + np.outer(h * f0, h10) + np.outer(z1, h01) + np.outer(h * f1, h11))
        return out if np.ndim(t) else out[:, 0]
    return at


def integrate(fun, jac, t0, t1, z0, algebra, rtol, atol, max_step, t_out, events, stats, emit, knots=(),
              state=None):
    """Integrate ``dz/dt = fun(t, z)`` from ``t0`` to ``t1``, ending steps at ``knots``.

    Parameters
    ----------
    fun, jac
        Right-hand side and its Jacobian, in the form ``algebra`` takes (:class:`Dense`:
        ``(n + q, n + q)`` arrays whose integral columns are zero). [K/s, W]
    algebra
        The linear algebra of the system (:class:`Dense` for one run; the batch of
        variants has its own, block by block).
    rtol, atol
        Tolerances: relative, and an absolute one per component (array).
    t_out
        Output times in (t0, t1]; each is handed to ``emit(times, states)`` as soon
        as a step passes it (values from the step's cubic Hermite interpolant).
    events
        Terminal event functions ``g(t, z)`` with a ``direction``; the first zero
        crossing ends the integration: returns (event index, time, state).
    knots
        Times inside (t0, t1) where the right-hand side is not smooth (the inputs
        bend): no step crosses one.
    state
        A dict carried between calls (step size, Jacobian) so that a run made of
        several segments does not restart its step-size control.

    Returns
    -------
    None, or (index, time, state) of the event that fired.
    """
    state = {} if state is None else state
    la = algebra
    z = np.asarray(z0, dtype=float)
    nz = len(z)
    atol = np.broadcast_to(np.asarray(atol, dtype=float), (nz,))
    stops = [float(k) for k in knots if t0 < k < t1] + [float(t1)]
    t_start = state.setdefault("t_start", float(t0))
    t, f = float(t0), fun(t0, z)
    stats.nfev += 1
    h = state.get("h") or _initial_step(la, z, f, rtol, atol, t1 - t0)
    J, age, W_inv, lu_h = state.get("J"), state.get("age", 0), None, None
    rejected, fault = 0, None
    g_old = [ev(t, z) for ev in events]
    i_out = 0
    K = np.empty((4, nz))
    for t_stop in stops:
        while t < t_stop:
            if J is None or age >= JACOBIAN_AGE:
                J, age, lu_h = la.jacobian(jac, t, z), 0, None
                stats.njev += 1
            hh = min(h, max_step, t_stop - t)
            last = t + 1.05 * hh >= t_stop  # no sliver of a step left before the knot
            if last:
                hh = t_stop - t
            if hh < 1e-10 * max(1.0, abs(t)):
                if fault is not None:  # shortened to nothing by stages that were not finite: the model is undefined
                    raise fault        # there, which says more than a stalled solver
                raise Stalled(t, f"step size {hh:.3g} s too small at t = {t:.6g} s")
            if lu_h is None or not 1.0 / REUSE <= hh / lu_h <= REUSE:
                W_inv, lu_h = la.factor(J, GAMMA * hh), hh
                stats.nlu += 1
            # the matrix of the W-method is (lu_h / hh) J: with it, I - gamma hh A is the matrix inverted
            # for lu_h, and the stages' A-terms are lu_h J (the method's order holds for any A)
            try:
                for i in range(4):
                    if i:
                        r = hh * fun(t + C[i] * hh, z + A[i, :i] @ K[:i])
                        stats.nfev += 1
                        K[i] = la.stage(W_inv, J, r, G[i, :i] @ K[:i], lu_h)
                    else:
                        K[i] = la.stage(W_inv, J, hh * f, None, lu_h)
                z_new = z + B @ K
                en = la.rms(((B - B_HAT) @ K) / la.scale(z, z_new, f, t + hh - t_start, rtol, atol))
            except NonFinite as exc:  # a stage left the physical range: the step was too long
                stats.nfev += 1
                en, fault = np.nan, exc
            else:
                fault = None
            if not en <= 1.0:  # also catches a nan from a stage that left the physical range
                h = hh * max(_SHRINK, _SAFETY * en ** (-1.0 / ORDER)) if np.isfinite(en) else hh * _SHRINK
                rejected += 1
                stats.nreject += 1
                if rejected >= 2 and age:
                    J = None  # twice in a row: a fresh Jacobian before trying again
                continue
            rejected = 0
            t_new = t_stop if last else t + hh  # exactly on the knot, whatever t + hh rounds to
            f_new = fun(t_new, z_new)
            stats.nfev += 1
            dense = _hermite(t, hh, z, f, z_new, f_new)
            hit = first_crossing(events, g_old, t, t_new, z_new, lambda: dense)
            t_emit = hit[1] if hit else t_new
            j = i_out
            while j < len(t_out) and t_out[j] <= t_emit:
                j += 1
            if j > i_out:
                tt = np.asarray(t_out[i_out:j], dtype=float)
                if len(tt) == 1 and tt[0] == t_new:
                    Z = z_new[:, None]  # most steps end on an output time (a knot of a 1 Hz cycle)
                else:
                    Z = dense(tt)
                    if tt[-1] == t_new:
                        Z[:, -1] = z_new  # the step's own end value, not the interpolant's rounding of it
                emit(tt, Z)
                i_out = j
            stats.nsteps += 1
            age += 1
            fac = _GROW if en == 0 else min(_GROW, max(_SHRINK, _SAFETY * en ** (-1.0 / ORDER)))
            # a step cut short by a knot does not shrink the step that follows
            h = max(h, hh * fac) if (hh < h and fac >= 1) else hh * fac
            if hit:
                ze = dense(hit[1])
                emit(np.array([hit[1]]), ze[:, None])
                state.update(h=h, J=J, age=age)
                return hit[0], hit[1], ze
            t, z, f = t_new, z_new, f_new
    state.update(h=h, J=J, age=age)
    return None


def first_crossing(events, g_old, t_old, t_new, z_new, dense_of):
    """The first terminal event crossed in a step: (event index, time) or None; updates ``g_old``.

    ``dense_of()`` gives the step's interpolant (made only when an event is crossed); the
    crossing is located on it to 1e-12 s.
    """
    hit = None
    for k, ev in enumerate(events):
        g_new = ev(t_new, z_new)
        d = ev.direction
        crosses = (g_old[k] < 0 <= g_new) if d > 0 else (g_old[k] > 0 >= g_new) if d < 0 else (
            g_old[k] * g_new <= 0 and g_old[k] != g_new)
        if crosses and g_old[k] != 0:
            dense = dense_of()
            te = brentq(lambda tt: ev(tt, dense(tt)), t_old, t_new, xtol=1e-12, rtol=1e-14)
            if hit is None or te < hit[1]:
                hit = (k, te)
        g_old[k] = g_new
    return hit


def _initial_step(la, z, f, rtol, atol, span):
    """First step from the size of the temperatures and of their rates (Hairer, Norsett and Wanner,
    Sec. II.4); the energy integrals start at zero, so their scale says nothing yet."""
    scale = atol + rtol * np.abs(z)
    only_T = la.temperatures(len(z))
    d0, d1 = la.rms(np.where(only_T, z / scale, 0.0)), la.rms(np.where(only_T, f / scale, 0.0))
    h = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
    return min(h, span)
