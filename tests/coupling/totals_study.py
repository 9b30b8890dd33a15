"""Total-derivative check helpers: analytic totals (fwd and rev) against a central-difference step study.

The reference is a plain central difference, f'(x) ~ (f(x + h) - f(x - h)) / 2h, evaluated with a
full coupled analysis (``run_model``) at each perturbed point. Its error is truncation
(f''' h^2 / 6) plus round-off (~ eps_solve |f| / h, where eps_solve ~ the coupled solver's relative
tolerance), so no single h fits every design variable. The step study evaluates every column at
several relative steps h = s * x_ref, removes the h^2 truncation term from each pair of consecutive
steps (Richardson extrapolation, h_k^2 D(h_k+1) - h_k+1^2 D(h_k) over h_k^2 - h_k+1^2: the round-off
of the smaller step times ~1.1 remains) and takes, entry by entry, the extrapolated estimate whose
value changes least towards both neighbouring ones (the middle of the flattest stretch of the step
study, its plateau) - a choice made without looking at the analytic derivative. (Without the
extrapolation the plateau of d hinge moment / d tip skin thickness at cant 90, nonlinear coupling,
sat at h = 1e-3 with 1.6e-5 of round-off; a fit D(h) = J + c2 h^2 + c4 h^4 over six steps from 2e-3
to 2e-2 puts the derivative 5e-6 from the analytic one, and so does the extrapolated plateau.)
"""
import numpy as np
from openmdao.utils.assert_utils import assert_check_totals

RELATIVE_STEPS = (1e-2, 1e-3, 1e-4, 1e-5)


def central_difference_study(prob, of, wrt, x_ref, steps=RELATIVE_STEPS):
    """Central differences of ``of`` w.r.t. ``wrt`` at each relative step.

    prob  : a set-up ``om.Problem`` at the point of linearisation (restored on return)
    of    : list of output names
    wrt   : dict {input name: indices (list of flat indices) or None for all}
    x_ref : dict {input name: reference magnitude (same units as the input)}; h = s * x_ref
    Returns {(of, wrt): array (n_steps, n_of, n_wrt_indices)} and the steps.
    """
    base = {name: prob.get_val(name).copy() for name in wrt}
    out = {}
    for name, idx in wrt.items():
        x0 = base[name]
        flat = np.arange(x0.size) if idx is None else np.asarray(idx)
        sizes = {o: prob.get_val(o).size for o in of}
        for o in of:
            out[o, name] = np.zeros((len(steps), sizes[o], flat.size))
        for k, s in enumerate(steps):
            h = s * x_ref[name]
            for c, i in enumerate(flat):
                vals = []
                for sign in (1.0, -1.0):
                    x = x0.copy().ravel()
                    x[i] += sign * h
                    prob.set_val(name, x.reshape(x0.shape))
                    prob.run_model()
                    vals.append({o: prob.get_val(o).ravel().copy() for o in of})
                for o in of:
                    out[o, name][k, :, c] = (vals[0][o] - vals[1][o]) / (2.0 * h)
        prob.set_val(name, x0)
    prob.run_model()
    return out, steps


def richardson(study, steps):
    """(n_steps - 1, ...) estimates free of the h^2 term, one per pair of consecutive steps."""
    h = np.asarray(steps, dtype=float).reshape((-1,) + (1,) * (study.ndim - 1))
    h1, h2 = h[:-1] ** 2, h[1:] ** 2
    return (h1 * study[1:] - h2 * study[:-1]) / (h1 - h2)


def plateau_estimate(study):
    """Entry by entry, the estimate at the interior step k minimising max(|e_k - e_k-1|, |e_k+1 - e_k|).

    study : (n_steps >= 3, ...) estimates for decreasing steps. Returns (best (...), step index (...)).
    """
    change = np.abs(np.diff(study, axis=0))            # (n_steps - 1, ...)
    spread = np.maximum(change[:-1], change[1:])       # (n_steps - 2, ...) at the interior steps
    k = np.argmin(spread, axis=0) + 1
    best = np.take_along_axis(study, k[None], axis=0)[0]
    return best, k


def worst_solve_error(J, ref, mode):
    """The largest error of J against ref on the scale a linear-solver tolerance bounds.

    J, ref: {(of, wrt): array (n_of, n_wrt)} with the same keys. A reverse (adjoint) solve per output
    entry that stops at a tolerance relative to its right-hand side errs by ~rtol kappa times the
    largest entry of that Jacobian ROW; a forward solve per design-variable entry by ~rtol kappa
    times the largest entry of that COLUMN. mode "rev": max|J - ref| / max|ref| along each row;
    "fwd": along each column. (Against one small block's own largest entry the same error looks
    larger as the block shrinks: that is not what the tolerance bounds.)
    """
    if mode not in ("fwd", "rev"):
        raise ValueError(f"worst_solve_error: mode must be 'fwd' or 'rev', got {mode!r}")
    group = 0 if mode == "rev" else 1
    axis = 1 if mode == "rev" else 0
    worst = 0.0
    for name in {k[group] for k in ref}:
        keys = [k for k in ref if k[group] == name]
        stack = np.hstack if mode == "rev" else np.vstack
        scale = np.max(stack([np.abs(ref[k]) for k in keys]), axis=axis)
        err = np.max(stack([np.abs(J[k] - ref[k]) for k in keys]), axis=axis)
        if np.any(err[scale == 0.0] != 0.0):
            raise AssertionError(f"worst_solve_error: {name} has a zero reference {('row', 'column')[group]} "
                                 "where J is not zero")
        worst = max(worst, float(np.max(err[scale > 0.0] / scale[scale > 0.0], initial=0.0)))
    return worst


def analytic_totals(prob, of, wrt):
    """``compute_totals`` as a dict {(of, wrt): array (n_of, n_wrt_indices)} in the problem's mode.

    The ``wrt`` entries must be design variables of the problem with those indices (so that only
    those columns are seeded in forward mode).
    """
    dvs = prob.model.get_design_vars(use_prom_ivc=True)
    for name, idx in wrt.items():
        have = dvs[name]["indices"]
        have = None if have is None else list(have.as_array())
        if (None if idx is None else list(idx)) != have:
            raise ValueError(f"analytic_totals: {name!r} must be a design variable with indices {idx}, got {have}")
    J = prob.compute_totals(of=of, wrt=list(wrt))
    return {(o, name): np.atleast_2d(J[o, name]) for o in of for name in wrt}


def compare_totals(J_fwd, J_rev, study, steps, rtol=1e-5, atol_rel=1e-5, out=print):
    """Assert analytic fwd and rev totals equal the plateau of the extrapolated central differences
    (``assert_check_totals``).

    Per (of, wrt) block: |J - J_fd| <= atol + rtol |J_fd| entrywise with atol = atol_rel * max|J_fd|
    of the block (so an entry that is zero in the physics is held to the block's scale, not to an
    absolute number in arbitrary units). Prints the step study. Returns the worst relative
    block error max|J - J_fd| / max|J_fd|.
    """
    worst = 0.0
    out(f"{'of':>24s} {'wrt':>14s} {'max|J_fd|':>10s} {'steps (rel)':>12s} "
        + " ".join(f"{'err@' + format(s, '.0e'):>10s}" for s in steps) + f" {'plateau':>10s} {'fwd-rev':>9s}")
    for key, Jfd_steps in study.items():
        Jf, Jr = J_fwd[key], J_rev[key]
        best, k = plateau_estimate(richardson(Jfd_steps, steps))
        k = k + 1                                       # (label an extrapolation by its smaller step)
        scale = np.max(np.abs(best))
        denom = scale if scale > 0 else 1.0
        errs = [np.max(np.abs(Jf - Jfd_steps[i])) / denom for i in range(len(steps))]
        err = max(np.max(np.abs(Jf - best)), np.max(np.abs(Jr - best))) / denom
        fr = np.max(np.abs(Jf - Jr)) / denom
        used = sorted({steps[i] for i in np.ravel(k)})
        out(f"{key[0]:>24s} {key[1]:>14s} {scale:10.3e} {','.join(format(s, '.0e') for s in used):>12s} "
            + " ".join(f"{e:10.1e}" for e in errs) + f" {err:10.1e} {fr:9.1e}")
        worst = max(worst, err if scale > 0 else 0.0)
        data = {key: {"J_fd": best, "J_fwd": Jf, "J_rev": Jr}}
        # zero blocks (e.g. d mass / d twist) must be zero analytically too: atol 1e-12
        assert_check_totals(data, atol=atol_rel * scale if scale > 0 else 1e-12, rtol=rtol)
    return worst
