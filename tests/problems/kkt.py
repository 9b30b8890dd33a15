"""First-order optimality (KKT) check at an optimiser's answer, from analytic totals.

In the driver's scaled space (x / ref, f / ref of ``add_design_var``/``add_constraint``), with f the objective, c_i the active constraints (equalities, and
inequalities within ``active_tol`` of their bound) and the design variables split into free ones
and ones on a bound:

    grad f + sum_i lambda_i grad c_i = 0      on the free design variables,

lambda from linear least squares. Reported: the residual |grad_free L| / |grad_free f|, the
multipliers with their sign conditions (for c <= upper, lambda >= 0; for c >= lower, lambda <= 0
with L = f + lambda c), and, for each design variable on a bound, the sign of dL/dx that keeps it
there (>= 0 at a lower bound, <= 0 at an upper bound).
"""
from dataclasses import dataclass

import numpy as np


@dataclass
class KKTResult:
    residual: float          # |grad_free L| / |grad_free f|
    multipliers: dict        # {constraint (index): lambda}
    sign_violations: list    # descriptions of wrong-signed multipliers / bound gradients
    n_free: int              # free design variables
    n_active: int            # active constraint rows


def _unit(meta):
    """The driver's scaling unit of a design variable / response: x_scaled = (x - ref0) / unit."""
    if meta.get("ref") is not None:
        return np.asarray(meta["ref"], dtype=float) - np.asarray(meta.get("ref0") or 0.0, dtype=float)
    if meta.get("scaler") is not None:
        return 1.0 / np.asarray(meta["scaler"], dtype=float)
    return 1.0


def kkt_check(prob, active_tol=1e-6, bound_tol=1e-6):
    """KKT residual at the current point of ``prob``; tolerances relative to the bounds' magnitude."""
    driver = prob.driver
    dv_meta = prob.model.get_design_vars(use_prom_ivc=True)
    con_meta = prob.model.get_constraints(use_prom_ivc=True)
    obj = list(prob.model.get_objectives(use_prom_ivc=True))[0]
    # values and bounds unscaled (as the metadata keeps them); the Lagrangian is formed on the
    # driver-scaled gradients so that the residual norm does not mix units
    x = driver.get_design_var_values(driver_scaling=False)
    cvals = driver.get_constraint_values(driver_scaling=False)
    obj_meta = prob.model.get_objectives(use_prom_ivc=True)[obj]
    J = prob.compute_totals(of=[obj] + list(con_meta), wrt=list(dv_meta), driver_scaling=False)
    col_unit = np.concatenate([np.broadcast_to(_unit(m), np.atleast_1d(x[n]).shape) for n, m in dv_meta.items()])

    def row(of):
        meta = obj_meta if of == obj else con_meta[of]
        G = np.hstack([np.atleast_2d(J[of, w]) for w in dv_meta]) * col_unit[None, :]
        return G / np.atleast_1d(_unit(meta))[:, None]

    grad_f = row(obj).ravel()
    free, signs = [], []
    k = 0
    for name, meta in dv_meta.items():
        xv = np.atleast_1d(x[name])
        lo = np.broadcast_to(meta["lower"], xv.shape)
        up = np.broadcast_to(meta["upper"], xv.shape)
        for i, v in enumerate(xv):
            scale = max(abs(lo[i]), abs(up[i]), 1e-300) if np.isfinite(lo[i]) and np.isfinite(up[i]) else max(abs(v), 1.0)
            if v - lo[i] <= bound_tol * scale:
                signs.append((k, +1, f"{name}[{i}] at lower bound"))
            elif up[i] - v <= bound_tol * scale:
                signs.append((k, -1, f"{name}[{i}] at upper bound"))
            else:
                free.append(k)
            k += 1
    rows, labels, kinds = [], [], []
    for name, meta in con_meta.items():
        c = np.atleast_1d(cvals[name])
        G = row(name)
        tol = active_tol * np.broadcast_to(_unit(meta), c.shape)
        big = 1e29
        for i, v in enumerate(c):
            up = None if meta["upper"] is None else np.broadcast_to(meta["upper"], c.shape)[i]
            lo = None if meta["lower"] is None else np.broadcast_to(meta["lower"], c.shape)[i]
            if meta["equals"] is not None:
                kinds.append(0)
            elif up is not None and abs(up) < big and up - v <= tol[i]:
                kinds.append(+1)
            elif lo is not None and abs(lo) < big and v - lo <= tol[i]:
                kinds.append(-1)
            else:
                continue
            rows.append(G[i])
            labels.append(f"{name}[{i}]")
    A = np.array(rows).reshape(len(rows), grad_f.size)
    free = np.array(free, dtype=int)
    if len(rows):
        lam, *_ = np.linalg.lstsq(A[:, free].T, -grad_f[free], rcond=None)
    else:
        lam = np.zeros(0)
    grad_L = grad_f + A.T @ lam
    denom = np.linalg.norm(grad_f[free]) if free.size else 1.0
    residual = float(np.linalg.norm(grad_L[free]) / max(denom, 1e-300)) if free.size else 0.0
    violations = []
    for l, kind, lab in zip(lam, kinds, labels):
        if kind == +1 and l < -1e-6 * max(1.0, np.abs(lam).max()):
            violations.append(f"{lab}: upper-bound constraint with lambda {l:.3e} < 0")
        if kind == -1 and l > 1e-6 * max(1.0, np.abs(lam).max()):
            violations.append(f"{lab}: lower-bound constraint with lambda {l:.3e} > 0")
    scale = max(np.abs(grad_f).max(), 1e-300)
    for k, sign, lab in signs:
        if sign * grad_L[k] < -1e-4 * scale:
            violations.append(f"{lab}: dL/dx = {grad_L[k]:.3e} would move it off the bound")
    return KKTResult(residual, dict(zip(labels, lam)), violations, int(free.size), len(rows))
