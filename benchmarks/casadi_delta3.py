"""Independent CasADi + IPOPT reference solution of the Delta III GTO problem (thesis Sec 4.2).

A benchmark-only script (``pip install lvmdo[bench]``, i.e. ``casadi``); it does not import lvmdo
and lvmdo does not import it. It is written from the thesis's formulation, not from lvmdo's code,
so that the two solutions check each other; it uses the same numbers as
``studies/delta3_gto.toml`` and ``lvmdo/constants.py`` (Table 4.1 Earth, Table 4.2 vehicle with
the GPOPS-II / SOCS unit thrusts, Eq 4.59 launch site, Eqs 4.61-4.65 target).

Formulation (thesis Eqs 4.41-4.73, App C.3):
  * 3-DOF point mass in ECI: r' = v, v' = T/m u + D/m - mu r/|r|^3, m' = -mdot (Eqs 4.24-4.25),
    drag D = -1/2 rho C_D S |v_rel| v_rel with v_rel = v - omega_e k x r, exponential atmosphere
    rho = rho0 exp(-(|r| - R_e)/H) (Eq 4.41); thrust and mdot constant per phase (Eqs 4.42-4.51).
  * 4 phases (6 boosters + core, 3 boosters + core, core, upper stage); t1, t2, t3 fixed, t4 free
    (at most 700 s of upper-stage burn); mass drops of the jettisoned dry masses (Eqs 4.70-4.72);
    control u with |u| = 1 at every collocation point (path constraint, -1 <= u_i <= 1).
  * Final orbit a, e, i, RAAN, argp (Eqs 4.61-4.65), true anomaly free, stated in the smooth
    equivalent form: angular-momentum vector h = sqrt(mu p) w(i, RAAN) (3 equations: i, RAAN,
    p = a (1 - e^2)) and the eccentricity vector's two in-plane components, e_vec . P = e,
    e_vec . Q = 0 (argp, e); a then follows from p and e. No atan2 branch, no singular Jacobian.
  * Objective: maximise the final mass (Eq 4.73).
  * Direct collocation on Legendre-Gauss-Radau points as in GPOPS-II: per phase N intervals of
    equal length, K LGR points per interval (including its start, tau = -1), the state a degree-K
    polynomial through those K points and the interval's end; controls at the collocation points.
    10 x 4 gives 1629 NLP variables (one free time); with GPOPS-II's 8 phase start and end times
    as variables that is the thesis's 1636 (Sec 4.2.5).
  * IPOPT through CasADi (exact Hessian by algorithmic differentiation, MUMPS), tol 1e-6 as the
    study's driver; nondimensional variables (R_e, sqrt(R_e^3/mu), initial mass).
  * Initial guess of thesis Sec 4.2.4: constant r0, v0 in phases 1-2, the target orbit's perigee
    state (Eqs 4.77-4.78) in phases 3-4, mass linear between the known phase bounds, u = [0 1 0].

    python benchmarks/casadi_delta3.py [--intervals 10] [--points 4] [--json] [--verbose] [--check]

Published optimum (studies/delta3_gto.toml): final mass 7529.712 kg (SOCS), t_f 924.1413 s (PSOPT).
"""
import argparse
import json
import math
import resource
import sys
import time

_T_START = time.perf_counter()

import casadi as ca  # noqa: E402
import numpy as np  # noqa: E402

_T_IMPORTED = time.perf_counter()

# ---- Constants: thesis Table 4.1 (WGS-84), the values of lvmdo/constants.py -------------------
G0 = 9.80665              # m/s^2
R_E = 6378137.0           # m, equatorial radius
MU = 398600.4e9           # m^3/s^2
OMEGA_E = 7.29211585e-5   # rad/s
RHO0 = 1.225              # kg/m^3 (Eq 4.41)
H_SCALE = 7200.0          # m (Eq 4.41)
CD = 0.5                  # Sec 4.2.3
S_REF = math.pi * 4.0 ** 2 / 4.0   # m^2, 4 m fairing diameter

# ---- Vehicle: thesis Table 4.2 with the GPOPS-II / SOCS unit thrusts (studies/delta3_gto.toml) --
M_PAYLOAD = 4164.0
BOOSTER = dict(mp=17010.0, ms=2280.0, thrust=628500.0, tb=75.2, count=9)
STAGE1 = dict(mp=95550.0, ms=8830.0, thrust=1083100.0, tb=261.0)
STAGE2 = dict(mp=16820.0, ms=2480.0, thrust=110094.0, tb=700.0)

# ---- Launch site (Eq 4.59-4.60) and target orbit (Eqs 4.61-4.65) -------------------------------
LAT0 = math.radians(28.5)          # geocentric latitude on the sphere of radius R_e, inertial lon 0
TARGET = dict(a=24361140.0, e=0.7308, inc=math.radians(28.5), raan=math.radians(269.8),
              argp=math.radians(130.5))

# Published optimum the reference is validated against (studies/delta3_gto.toml header).
PUBLISHED_FINAL_MASS = 7529.712   # kg, Betts / SOCS
PUBLISHED_FINAL_TIME = 924.1413   # s, PSOPT
CHECK_TOL_KG = 1.0                # --check: the reference must reproduce them within these
CHECK_TOL_S = 0.1

# Nondimensional units: length R_e, time sqrt(R_e^3 / mu), mass = lift-off mass.
L_U = R_E
T_U = math.sqrt(R_E ** 3 / MU)
V_U = L_U / T_U
A_U = L_U / T_U ** 2
OBJ_UNIT = 1000.0   # kg, the objective's unit (see build)


def phases_data():
    """Per phase: name, thrust (N), mdot (kg/s), fixed duration (s or None), dry mass dropped at end."""
    mdot_b = BOOSTER["mp"] / BOOSTER["tb"]   # Eq 4.42
    mdot_1 = STAGE1["mp"] / STAGE1["tb"]
    mdot_2 = STAGE2["mp"] / STAGE2["tb"]
    tb, t1 = BOOSTER["tb"], STAGE1["tb"]
    return [  # Eqs 4.44-4.51, Table 4.3
        dict(name="boost6", thrust=6 * BOOSTER["thrust"] + STAGE1["thrust"], mdot=6 * mdot_b + mdot_1,
             duration=tb, drop=6 * BOOSTER["ms"]),
        dict(name="boost3", thrust=3 * BOOSTER["thrust"] + STAGE1["thrust"], mdot=3 * mdot_b + mdot_1,
             duration=tb, drop=3 * BOOSTER["ms"]),
        dict(name="core", thrust=STAGE1["thrust"], mdot=mdot_1, duration=t1 - 2 * tb, drop=STAGE1["ms"]),
        dict(name="upper", thrust=STAGE2["thrust"], mdot=mdot_2, duration=None, drop=0.0),
    ]


def liftoff_mass():
    """Eq 4.52."""
    return (BOOSTER["count"] * (BOOSTER["mp"] + BOOSTER["ms"]) + STAGE1["mp"] + STAGE1["ms"]
            + STAGE2["mp"] + STAGE2["ms"] + M_PAYLOAD)


def orbit_frame(inc, raan, argp):
    """Unit vectors P (to perigee), Q (in plane, 90 deg ahead) and W (orbit normal) in ECI."""
    cO, sO, cw, sw, ci, si = (math.cos(raan), math.sin(raan), math.cos(argp), math.sin(argp),
                              math.cos(inc), math.sin(inc))
    P = np.array([cO * cw - sO * sw * ci, sO * cw + cO * sw * ci, sw * si])
    Q = np.array([-cO * sw - sO * cw * ci, -sO * sw + cO * cw * ci, cw * si])
    W = np.array([sO * si, -cO * si, ci])
    return P, Q, W


def elements_to_rv(a, e, inc, raan, argp, nu, mu=MU):
    """Position and velocity (SI) of the orbit (a, e, i, RAAN, argp) at true anomaly nu."""
    P, Q, _ = orbit_frame(inc, raan, argp)
    p = a * (1 - e * e)
    r = p / (1 + e * math.cos(nu))
    return (r * (math.cos(nu) * P + math.sin(nu) * Q),
            math.sqrt(mu / p) * (-math.sin(nu) * P + (e + math.cos(nu)) * Q))


def rv_to_elements(r, v, mu=MU):
    """Classical elements (a, e, i, RAAN, argp, true anomaly) of an ECI state, numpy, radians."""
    r, v = np.asarray(r, float), np.asarray(v, float)
    rn, vn = np.linalg.norm(r), np.linalg.norm(v)
    h = np.cross(r, v)
    n = np.cross([0.0, 0.0, 1.0], h)
    ev = np.cross(v, h) / mu - r / rn
    e = np.linalg.norm(ev)
    a = 1.0 / (2.0 / rn - vn * vn / mu)
    inc = math.acos(h[2] / np.linalg.norm(h))
    raan = math.atan2(n[1], n[0]) % (2 * math.pi)
    argp = math.acos(np.dot(n, ev) / (np.linalg.norm(n) * e))
    if ev[2] < 0:
        argp = 2 * math.pi - argp
    nu = math.acos(np.clip(np.dot(ev, r) / (e * rn), -1, 1))
    if np.dot(r, v) < 0:
        nu = 2 * math.pi - nu
    return a, e, inc, raan, argp, nu


def lgr_points(k):
    """The k Legendre-Gauss-Radau points on [-1, 1) (tau_0 = -1): roots of P_{k-1} + P_k."""
    c = np.zeros(k + 1)
    c[k - 1] = 1.0
    c[k] = 1.0
    tau = np.sort(np.real(np.polynomial.legendre.legroots(c)))
    tau[0] = -1.0
    return tau


def differentiation_matrix(k):
    """D (k x k+1): derivative at the k LGR points of the Lagrange interpolant through LGR + {1}."""
    x = np.append(lgr_points(k), 1.0)
    n = len(x)
    w = np.array([1.0 / np.prod([x[j] - x[m] for m in range(n) if m != j]) for j in range(n)])
    D = np.zeros((n, n))
    for i in range(n):
        for j in range(n):
            if i != j:
                D[i, j] = (w[j] / w[i]) / (x[i] - x[j])
        D[i, i] = -np.sum(D[i, :])
    return D[:k, :]


def dynamics():
    """Nondimensional right-hand side f(x, u, T/(M_U A_U), mdot T_U/M_U) as a CasADi SX function."""
    x = ca.SX.sym("x", 7)
    u = ca.SX.sym("u", 3)
    thrust = ca.SX.sym("thrust")
    mdot = ca.SX.sym("mdot")
    r, v, m = x[0:3], x[3:6], x[6]
    rn = ca.sqrt(ca.dot(r, r))
    w = OMEGA_E * T_U
    v_rel = v - ca.vertcat(-w * r[1], w * r[0], 0.0)                      # v - omega x r
    speed_rel = ca.sqrt(ca.dot(v_rel, v_rel) + (1e-9 / V_U) ** 2)         # at rest at lift-off
    rho = RHO0 * ca.exp(-(rn - 1.0) * L_U / H_SCALE)                       # Eq 4.41, kg/m^3
    drag_coef = 0.5 * rho * CD * S_REF * L_U / x[6] / liftoff_mass()       # 1/2 rho Cd S / m, per L_U
    accel = thrust / m * u - drag_coef * speed_rel * v_rel - r / rn ** 3   # mu = 1
    return ca.Function("f", [x, u, thrust, mdot], [ca.vertcat(v, accel, -mdot)])


def build(intervals, points):
    """The NLP: variables, bounds, constraints, initial guess, and how to unpack a solution."""
    m0 = liftoff_mass()
    phases = phases_data()
    f = dynamics()
    D = differentiation_matrix(points)
    nk = intervals * points           # collocation points per phase
    ns = nk + 1                       # state nodes per phase

    r0 = R_E * np.array([math.cos(LAT0), 0.0, math.sin(LAT0)])                 # Eq 4.59
    v0 = np.cross([0.0, 0.0, OMEGA_E], r0)                                     # Eq 4.60
    rf, vf = elements_to_rv(TARGET["a"], TARGET["e"], TARGET["inc"], TARGET["raan"],
                            TARGET["argp"], 0.0)                               # Eqs 4.77-4.78

    # Known masses at the phase boundaries (Eqs 4.52-4.58); the last phase ends at >= payload.
    m_start, m_end = [], []
    m = m0
    for ph in phases:
        m_start.append(m)
        if ph["duration"] is not None:
            m_end.append(m - ph["mdot"] * ph["duration"])
            m = m_end[-1] - ph["drop"]
        else:
            m_end.append(M_PAYLOAD)
    t_starts = np.cumsum([0.0] + [ph["duration"] for ph in phases[:-1]])
    t4_max = STAGE2["tb"]

    w, lbw, ubw, w0 = [], [], [], []
    g, lbg, ubg = [], [], []
    layout = []
    dur4 = ca.SX.sym("dur4")          # upper-stage burn duration (s / T_U), the only free time
    w.append(dur4)
    lbw.append([0.0])
    ubw.append([t4_max / T_U])
    w0.append([t4_max / T_U])         # thesis guess t4 = t_{4,max}

    rmax, vmax = 2.0, 10000.0 / V_U   # Eqs 4.75-4.76
    prev_end = None
    for p, ph in enumerate(phases):
        X = ca.SX.sym(f"X{p}", 7, ns)
        U = ca.SX.sym(f"U{p}", 3, nk)
        lo = np.tile(np.r_[-rmax * np.ones(3), -vmax * np.ones(3), m_end[p] / m0][:, None], (1, ns))
        hi = np.tile(np.r_[rmax * np.ones(3), vmax * np.ones(3), m_start[p] / m0][:, None], (1, ns))
        if p == 0:   # lift-off state fixed
            lo[:, 0] = hi[:, 0] = np.r_[r0 / L_U, v0 / V_U, 1.0]
        rg, vg = (r0, v0) if p < 2 else (rf, vf)
        guess = np.tile(np.r_[rg / L_U, vg / V_U, 0.0][:, None], (1, ns))
        guess[6, :] = np.linspace(m_start[p], m_end[p], ns) / m0
        w += [ca.vec(X), ca.vec(U)]
        lbw += [lo.ravel(order="F"), -np.ones(3 * nk)]
        ubw += [hi.ravel(order="F"), np.ones(3 * nk)]
        w0 += [guess.ravel(order="F"), np.tile([0.0, 1.0, 0.0], nk)]
        layout.append((X, U))

        dur = ph["duration"] / T_U if ph["duration"] is not None else dur4
        h_half = dur / intervals / 2.0
        thrust = ph["thrust"] / (m0 * A_U)
        mdot = ph["mdot"] * T_U / m0
        # Collocation defects: D X_interval = (h/2) f(X_k, U_k) at the K LGR points of each interval.
        Xc = ca.horzcat(*[X[:, i * points + j] for i in range(intervals) for j in range(points)])
        F = f.map(nk)(Xc, U, thrust, mdot)
        for i in range(intervals):
            Xi = X[:, i * points:(i + 1) * points + 1]
            defect = ca.mtimes(Xi, D.T) - h_half * F[:, i * points:(i + 1) * points]
            g.append(ca.vec(defect))
            lbg.append(np.zeros(7 * points))
            ubg.append(np.zeros(7 * points))
        # |u| = 1 at every collocation point.
        g.append(ca.sum1(U * U).T)
        lbg.append(np.ones(nk))
        ubg.append(np.ones(nk))
        # Linkage: r, v continuous; m drops by the jettisoned dry mass (Eqs 4.67-4.72).
        if prev_end is not None:
            g.append(X[:, 0] - prev_end[0] + ca.vertcat(np.zeros(6), prev_end[1] / m0))
            lbg.append(np.zeros(7))
            ubg.append(np.zeros(7))
        prev_end = (X[:, -1], ph["drop"])

    # Final orbit (Eqs 4.61-4.65) as h_vec = h_target and e_vec's in-plane components.
    Xf = layout[-1][0][:, -1]
    r, v = Xf[0:3], Xf[3:6]
    hv = ca.cross(r, v)
    ev = ca.cross(v, hv) - r / ca.sqrt(ca.dot(r, r))      # mu = 1
    P, Q, W = orbit_frame(TARGET["inc"], TARGET["raan"], TARGET["argp"])
    p_semi = TARGET["a"] * (1 - TARGET["e"] ** 2) / L_U
    g += [hv - math.sqrt(p_semi) * W, ca.dot(ev, P) - TARGET["e"], ca.dot(ev, Q)]
    lbg.append(np.zeros(5))
    ubg.append(np.zeros(5))

    # Objective in tonnes: with -m_f / m0 (~0.025) IPOPT stopped 0.2-0.5 kg short of the optimum at
    # 20-40 intervals (tol 1e-6 on a gradient of 1); in tonnes 7529.70 kg on every mesh.
    nlp = {"x": ca.vertcat(*w), "f": -Xf[6] * m0 / OBJ_UNIT, "g": ca.vertcat(*g)}
    bounds = dict(lbx=np.concatenate(lbw), ubx=np.concatenate(ubw), x0=np.concatenate(w0),
                  lbg=np.concatenate(lbg), ubg=np.concatenate(ubg))
    unpack = ca.Function("unpack", [nlp["x"]], [dur4] + [X for X, _ in layout] + [U for _, U in layout])
    return nlp, bounds, unpack, m0, t_starts


def solve(intervals=10, points=4, tol=1e-6, max_iter=500, verbose=False):
    """Build and solve; a dict of the result and the timings."""
    t0 = time.perf_counter()
    nlp, bounds, unpack, m0, t_starts = build(intervals, points)
    opts = {"ipopt.tol": tol, "ipopt.max_iter": max_iter, "ipopt.print_level": 5 if verbose else 0,
            "ipopt.linear_solver": "mumps", "print_time": verbose, "ipopt.sb": "yes"}
    solver = ca.nlpsol("solver", "ipopt", nlp, opts)
    t1 = time.perf_counter()
    sol = solver(**bounds)
    t2 = time.perf_counter()
    stats = solver.stats()
    parts = unpack(sol["x"])
    dur4 = float(parts[0]) * T_U
    Xf = np.array(parts[4])[:, -1]
    r, v, mf = Xf[0:3] * L_U, Xf[3:6] * V_U, Xf[6] * m0
    a, e, inc, raan, argp, nu = rv_to_elements(r, v)
    U = np.hstack([np.array(u) for u in parts[5:9]])
    return {
        "status": stats["return_status"], "success": bool(stats["success"]),
        "iterations": int(stats["iter_count"]),
        "final_mass_kg": float(mf), "final_time_s": float(t_starts[-1] + dur4),
        "orbit": {"a_m": a, "e": e, "inc_deg": math.degrees(inc), "raan_deg": math.degrees(raan),
                  "argp_deg": math.degrees(argp), "true_anomaly_deg": math.degrees(nu)},
        "max_control_norm_error": float(np.max(np.abs(np.sum(U * U, axis=0) - 1.0))),
        "intervals": intervals, "points": points, "nlp_variables": int(nlp["x"].numel()),
        "nlp_constraints": int(nlp["g"].numel()),
        "timing": {"import_s": _T_IMPORTED - _T_START, "build_s": t1 - t0, "solve_s": t2 - t1},
        "published": {"final_mass_kg": PUBLISHED_FINAL_MASS, "final_time_s": PUBLISHED_FINAL_TIME},
    }


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--intervals", type=int, default=10, help="mesh intervals per phase (default 10)")
    ap.add_argument("--points", type=int, default=4, help="LGR collocation points per interval (default 4)")
    ap.add_argument("--tol", type=float, default=1e-6)
    ap.add_argument("--max-iter", type=int, default=500)
    ap.add_argument("--json", action="store_true", help="print the result as JSON")
    ap.add_argument("--verbose", action="store_true", help="IPOPT's iteration log")
    ap.add_argument("--check", action="store_true",
                    help=f"exit 1 unless optimal with the final mass within {CHECK_TOL_KG} kg of SOCS's "
                         f"{PUBLISHED_FINAL_MASS} kg and t_f within {CHECK_TOL_S} s of PSOPT's")
    args = ap.parse_args(argv)
    res = solve(args.intervals, args.points, args.tol, args.max_iter, args.verbose)
    res["peak_rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    if args.json:
        print(json.dumps(res, indent=2))
    else:
        o = res["orbit"]
        print(f"{res['status']} in {res['iterations']} iterations: final mass {res['final_mass_kg']:.3f} kg, "
              f"t_f {res['final_time_s']:.3f} s (published {PUBLISHED_FINAL_MASS} kg, {PUBLISHED_FINAL_TIME} s)")
        print(f"orbit a {o['a_m']:.1f} m, e {o['e']:.6f}, i {o['inc_deg']:.4f}, RAAN {o['raan_deg']:.4f}, "
              f"argp {o['argp_deg']:.4f}, true anomaly {o['true_anomaly_deg']:.4f} deg")
        print(f"NLP {res['nlp_variables']} variables, {res['nlp_constraints']} constraints; "
              f"build {res['timing']['build_s']:.2f} s, solve {res['timing']['solve_s']:.2f} s, "
              f"peak RSS {res['peak_rss_mb']:.0f} MB")
    if not res["success"]:
        return 1
    if args.check:
        dm = res["final_mass_kg"] - PUBLISHED_FINAL_MASS
        dt = res["final_time_s"] - PUBLISHED_FINAL_TIME
        ok = abs(dm) <= CHECK_TOL_KG and abs(dt) <= CHECK_TOL_S
        print(f"check {'passed' if ok else 'FAILED'}: final mass {dm:+.3f} kg, t_f {dt:+.3f} s from the published optimum",
              file=sys.stderr)
        return 0 if ok else 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
