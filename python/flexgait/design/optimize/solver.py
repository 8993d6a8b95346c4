"""The solvers of the transcribed problem: a constrained Gauss-Newton method (the default: every
term is a least-squares residual, the HAT rows equality constraints) and IPOPT through CasADi
with a limited-memory Hessian; and what both need to run fast — numeric CasADi callbacks with
exact Jacobians, a sparse-times-dense product, OpenBLAS on one thread."""

from __future__ import annotations

import time

import numpy as np

__all__ = ["gauss_newton", "ipopt", "callback", "sparse_times", "OneBlasThread"]


def callback(name: str, n: int, rows: int, value, jacobian):
    """A CasADi Function of p (n,) with ``rows`` outputs, computed by ``value(p)`` and with the
    Jacobian ``jacobian(p)`` (rows, n) — both numeric, so that IPOPT's derivative requests cost
    one NumPy product each (an MX graph around a dense Jacobian was 100x slower)."""
    import casadi as ca

    class Jacobian(ca.Callback):
        def __init__(self):
            ca.Callback.__init__(self)
            self.construct(name + "_jac", {})

        def get_n_in(self):
            return 2

        def get_n_out(self):
            return 1

        def get_sparsity_in(self, i):
            return ca.Sparsity.dense(n, 1) if i == 0 else ca.Sparsity(rows, 1)

        def get_sparsity_out(self, i):
            return ca.Sparsity.dense(rows, n)

        def eval(self, arg):
            return [jacobian(np.array(arg[0]).ravel())]

    class Values(ca.Callback):
        def __init__(self):
            ca.Callback.__init__(self)
            self.construct(name, {})

        def get_n_in(self):
            return 1

        def get_n_out(self):
            return 1

        def get_sparsity_in(self, i):
            return ca.Sparsity.dense(n, 1)

        def get_sparsity_out(self, i):
            return ca.Sparsity.dense(rows, 1)

        def eval(self, arg):
            return [value(np.array(arg[0]).ravel())]

        def has_jacobian(self):
            return True

        def get_jacobian(self, fname, inames, onames, opts):
            self._jac = Jacobian()  # kept: CasADi holds only a weak reference to a Callback
            x = ca.MX.sym(inames[0], n)
            o = ca.MX.sym(inames[1], ca.Sparsity(rows, 1))
            return ca.Function(fname, [x, o], [self._jac(x, o)], inames, onames, opts)

    return Values()


def sparse_times(m, dense: np.ndarray) -> np.ndarray:
    """A CasADi sparse matrix times a dense one, by its nonzeros (the derivatives of the terms in
    the callback's outputs are very sparse; a dense product was most of a Jacobian's cost)."""
    sp = m.sparsity()
    rows = np.asarray(sp.row(), int)
    values = np.asarray(m.nonzeros(), float)
    try:  # SciPy's sparse product when it is there (10x faster than np.add.at)
        from scipy.sparse import csc_matrix
    except ImportError:
        cols = np.repeat(np.arange(m.shape[1]), np.diff(np.asarray(sp.colind(), int)))
        out = np.zeros((m.shape[0], dense.shape[1]))
        np.add.at(out, rows, values[:, None] * dense[cols])
        return out
    return np.asarray(csc_matrix((values, rows, np.asarray(sp.colind(), int)), shape=m.shape) @ dense)


class OneBlasThread:
    """Runs every loaded OpenBLAS on one thread while the solver runs, if it can find them
    (ctypes on the loaded libraries; otherwise nothing changes). Why: the KKT solves are
    ~1000 x 1000, where OpenBLAS's threads only contend — on the 2-core machine under load a solve
    took 0.40 s with its threads and 0.04 s with one (OPENBLAS_NUM_THREADS=1 does the same from
    outside). Every one, not the first found: once IPOPT has run, CasADi's own OpenBLAS is loaded
    too, and setting it alone left NumPy's threaded, the solves' rounding and so their results
    depending on what the process had run before."""

    _NAMES = (("scipy_openblas_get_num_threads64_", "scipy_openblas_set_num_threads64_"),
              ("openblas_get_num_threads64_", "openblas_set_num_threads64_"),
              ("openblas_get_num_threads", "openblas_set_num_threads"))

    def __enter__(self):
        self._restore = []
        try:
            import ctypes

            with open("/proc/self/maps") as fh:
                libs = sorted({ln.split()[-1] for ln in fh if "openblas" in ln.lower() and ".so" in ln.split()[-1]})
            for path in libs:
                lib = ctypes.CDLL(path)
                for get, set_ in self._NAMES:
                    if hasattr(lib, get) and hasattr(lib, set_):
                        old, setter = getattr(lib, get)(), getattr(lib, set_)
                        setter(1)
                        self._restore.append((setter, old))
                        break
        except (OSError, AttributeError, ValueError):
            pass
        return self

    def __exit__(self, *exc):
        for setter, old in reversed(self._restore):
            if old:
                setter(int(old))
        return False


def ipopt(ca, fcb, gcb, n, p0, lbx, ubx, lbg, ubg, max_iter, tol, max_wall_time, print_level):
    p = ca.MX.sym("p", n)
    obj, G = fcb(p), gcb(p)
    opts = {"ipopt.hessian_approximation": "limited-memory", "ipopt.max_iter": max_iter, "ipopt.tol": tol,
            "ipopt.constr_viol_tol": 1e-9, "ipopt.print_level": print_level, "print_time": print_level > 0,
            "ipopt.max_wall_time": max_wall_time, "ipopt.limited_memory_max_history": 30,
            "ipopt.mu_strategy": "adaptive", "ipopt.sb": "yes"}
    solver = ca.nlpsol("flexgait_gait", "ipopt", {"x": p, "f": obj, "g": G}, opts)
    t0 = time.perf_counter()
    sol = solver(x0=p0, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
    solve_time = time.perf_counter() - t0
    stats = solver.stats()
    return np.array(sol["x"]).ravel(), {"method": "ipopt", "return_status": stats["return_status"],
                                        "success": bool(stats["success"]), "iter_count": int(stats["iter_count"]),
                                        "kkt": float("nan")}, solve_time, float(sol["f"])


def gauss_newton(dyn, L, l0, r_terms, g_terms, p0, lbx, ubx, lbg, ubg, max_iter, tol, max_wall_time, print_level,
                  extras=()):
    """Constrained Gauss-Newton (Levenberg-Marquardt damped) for min ||r(p)||^2 s.t. g(p) = 0:
    each step solves the KKT system of the linearised problem exactly, so the HAT rows are
    driven to zero with the exact Jacobian and the Hessian of the least-squares objective is
    J'J — exact for the tracking terms, which are linear. Equality constraints only; bounds that
    fix a variable (lbx == ubx) remove it, other bounds are projected. ``extras`` (stability.Stability,
    terms.SpeedRange) add residual rows whose Jacobians are formed only at accepted iterates (trial
    points need values only; the stability term's Jacobian costs 27 grids or more)."""
    t0 = time.perf_counter()
    if np.any(lbg != ubg):
        raise ValueError("method 'gauss-newton' takes equality constraints only")
    fixed = lbx == ubx
    free = np.flatnonzero(~fixed)
    p = np.where(fixed, lbx, np.clip(p0, lbx, ubx))

    def evaluate(pv):
        y, Jy = dyn.evaluate(pv)
        rn, drn = r_terms(y)
        gv, dgv = g_terms(y)
        r = np.concatenate([L @ pv - l0, np.asarray(rn.full()).ravel()])
        J = np.vstack([L, sparse_times(drn, Jy)]) if rn.shape[0] else L
        for e in extras:
            r = np.concatenate([r, e.values(pv)])
            J = np.vstack([J, np.zeros((e.rows, len(pv)))])
        return r, J, np.asarray(gv.full()).ravel() - lbg, sparse_times(dgv, Jy)

    def with_gradient(pv, J):
        end = J.shape[0]
        for e in reversed(extras):
            J[end - e.rows:end] = e.jacobian(pv, len(pv))
            end -= e.rows
        return J

    def merit(r, g, rho):
        return 0.5 * r @ r + rho * np.abs(g).sum()

    r, J, g, Jg = evaluate(p)
    J = with_gradient(p, J)
    mu, rho, status, it = 1e-4, 1.0, "Maximum_Iterations_Exceeded", 0
    # Ctrl-C ends the solve at the last accepted iterate, which is returned (status
    # "User_Interrupt"), not lost
    try:
        for it in range(1, max_iter + 1):
            if time.perf_counter() - t0 > max_wall_time:
                status = "Maximum_WallTime_Exceeded"
                it -= 1
                break
            # scaled: unit columns of [J; Jg] and unit constraint rows, or the KKT solve loses the
            # digits the contact's stiffness puts between the HAT's and the joints' columns
            Jf, Jgf = J[:, free], Jg[:, free]
            S = 1.0 / np.sqrt((Jf ** 2).sum(axis=0) + (Jgf ** 2).sum(axis=0) + 1e-300)
            Rg = 1.0 / np.sqrt(((Jgf * S) ** 2).sum(axis=1) + 1e-300)
            Js, Jgs = Jf * S, (Jgf * S) * Rg[:, None]
            A = Js.T @ Js
            grad = Js.T @ r
            m = len(g)
            accepted = False
            while mu < 1e12:
                K = np.block([[A + mu * np.eye(len(free)), Jgs.T], [Jgs, np.zeros((m, m))]])
                try:
                    sol = np.linalg.solve(K, -np.concatenate([grad, Rg * g]))
                except np.linalg.LinAlgError:
                    mu *= 10.0
                    continue
                z, lam = sol[:len(free)], sol[len(free):] * Rg
                d = S * z
                rho = max(rho, 1.1 * np.abs(lam).max())
                trial = p.copy()
                trial[free] += d
                trial = np.clip(trial, lbx, ubx)
                try:
                    r2, J2, g2, Jg2 = evaluate(trial)
                except ValueError:  # a non-finite motion
                    mu *= 10.0
                    continue
                # the predicted decrease of the l1 merit function of the linearised problem
                pred = -(grad @ z + 0.5 * z @ (A @ z)) + rho * np.abs(g).sum()
                actual = merit(r, g, rho) - merit(r2, g2, rho)
                if actual > 1e-4 * pred or (pred <= 0 and actual >= 0):
                    accepted = True
                    break
                # second-order correction: the least-norm step back onto the linearised constraints
                # from the trial (the constraints' curvature can make the l1 merit reject a good step,
                # the Maratos effect; without it the damping stayed high and convergence was linear)
                try:
                    zc = -Jgs.T @ np.linalg.solve(Jgs @ Jgs.T, Rg * g2)
                except np.linalg.LinAlgError:
                    zc = np.zeros(len(free))
                soc = trial.copy()
                soc[free] += S * zc
                soc = np.clip(soc, lbx, ubx)
                try:
                    r3, J3, g3, Jg3 = evaluate(soc)
                    if merit(r, g, rho) - merit(r3, g3, rho) > 1e-4 * pred:
                        d, trial, r2, J2, g2, Jg2 = d + S * zc, soc, r3, J3, g3, Jg3
                        accepted = True
                        break
                except ValueError:
                    pass
                mu *= 10.0
            if not accepted:
                status = "Search_Direction_Becomes_Too_Small"
                break
            step = np.abs(d).max()
            f_old = 0.5 * r @ r
            p, r, J, g, Jg = trial, r2, with_gradient(trial, J2), g2, Jg2
            mu = max(mu / 10.0, 1e-12)
            if print_level:
                print(f"{it:4d}  f {0.5 * r @ r:.6e}  |g| {np.abs(g).max():.2e}  step {step:.2e}  mu {mu:.1e}")
            if np.abs(g).max() < 1e-10 and (abs(f_old - 0.5 * r @ r) <= tol * max(1.0, f_old) or step < 1e-12):
                status = "Solve_Succeeded"
                break
    except KeyboardInterrupt:
        status = "User_Interrupt"
    success = status == "Solve_Succeeded"
    # first-order optimality at the last iterate: the objective's gradient less its best
    # combination of the constraint gradients (least-squares multipliers), relative to the gradient
    grad = J[:, free].T @ r
    Jgf = Jg[:, free]
    lam = np.linalg.lstsq(Jgf.T, -grad, rcond=None)[0]
    kkt = float(np.abs(grad + Jgf.T @ lam).max() / max(1.0, np.abs(grad).max()))
    return p, {"method": "gauss-newton", "return_status": status, "success": success, "iter_count": it,
               "kkt": kkt}, time.perf_counter() - t0


