"""One static aeroelastic analysis of a model: build, solve, and collect the results a user reads.

``run_static`` returns a plain dict (the keys of ``aeroelastic static --json``); ``format_summary``
prints it; ``plot_static`` draws the deformation along the beam.
"""
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
from openmdao.api import AnalysisError

from aeroelastic_components.common import thread_pools
from aeroelastic_components.stability.validity import flag_word
from aeroelastic_components.solvers.openmdao_adapter import iteration_count, subsystem
from aeroelastic_components.coupling.static_model import (FlightPoint, ModelDefinition, build_problem,
                                                          point_factorisations)

POINT = "point"


def arc_length(x_struct0):
    """Arc length s (m) of each beam node from the root, along the beam line (the hinge pair adds 0)."""
    d = np.linalg.norm(np.diff(x_struct0, axis=0), axis=1)
    return np.concatenate([[0.0], np.cumsum(d)])


def flight_point(model, alpha_deg=None, mach=None, altitude=None, q=None, lift=None, name=POINT):
    """The FlightPoint of a checked model dict, with command-line overrides (a lift, N, from either:
    alpha trimmed to it, alpha_deg its start)."""
    fl = model["flight"]
    if altitude is None and q is None:
        altitude, q = fl["altitude"], fl["q"]
    return FlightPoint(name, alpha_deg=fl["alpha_deg"] if alpha_deg is None else alpha_deg,
                       mach=fl["mach"] if mach is None else mach, altitude=altitude, q=q,
                       lift_target=fl.get("lift") if lift is None else lift)


def collect(prob, name, rigid=False):
    """Results of flight point ``name`` of a solved problem as a JSON-ready dict."""
    def val(key, units=None):
        return prob.get_val(f"{name}.{key}", units=units)

    geo = prob.model.model.folding_wing
    has_wl = geo.winglet is not None
    out = {
        "CL": float(val("CL")[0]), "CDi": float(val("CDi")[0]), "CM": float(val("CM")[0]),
        "lift": float(val("lift", "N")[0]), "q": float(val("q", "Pa")[0]),
        "alpha_deg": float(val("alpha", "deg")[0]), "mach": float(val("mach")[0]),
        "winglet_normal_force": float(val("winglet_normal_force", "N")[0]) if has_wl else None,
        "hinge_moment": float(val("hinge_moment", "N*m")[0]) if has_wl else None,
    }
    x = prob.get_val("x_struct0", units="m")
    n = len(x)
    if rigid:
        zeros = np.zeros(n)
        out.update(tip_displacement=[0.0, 0.0, 0.0], max_translation=0.0, max_rotation=0.0, max_von_mises=None,
                   failure=None, root_bending_moment=None, translation=zeros.tolist(), rotation=zeros.tolist())
    else:
        out.update(
            tip_displacement=val("tip_displacement", "m").tolist(),
            max_translation=float(val("max_translation", "m")[0]),
            max_rotation=float(val("max_rotation", "rad")[0]),
            max_von_mises=float(np.max(val("von_mises", "Pa"))),
            failure=float(val("failure")[0]),
            root_bending_moment=float(val("root_bending_moment", "N*m")[0]),
            translation=val("translation", "m").tolist(), rotation=val("rotation", "rad").tolist())
        if has_wl:
            out["hinge_moment_structural"] = float(val("hinge_moment_structural", "N*m")[0])
    out["s"] = arc_length(x).tolist()
    out["x_struct0"] = x.tolist()
    out["u_nodes"] = (np.zeros((n, 6)) if rigid else prob.get_val(f"{name}.u_struct").reshape(-1, 6)).tolist()
    out["n_elements"] = geo.beam_layout.n_elements
    out["n_boxes"] = geo.aero_layout.n_boxes
    return out


def newton_iterations(prob, name):
    """Nonlinear iterations of the coupled loop of point ``name`` in the last run (0 for rigid)."""
    sub = (subsystem(prob.model, f"model.{name}.coupled")
           or subsystem(prob.model, f"model.{name}.trim.coupled"))      # a lift-trimmed point
    return iteration_count(sub.nonlinear_solver)


def trim_iterations(prob, name):
    """Trim Newton iterations of a lift-trimmed point ``name`` in the last run (None if untrimmed)."""
    trim = subsystem(prob.model, f"model.{name}.trim")
    return None if trim is None else iteration_count(trim.nonlinear_solver)


def static_aeroelastic_extras(d, point, q, operators=None):
    """Nastran's SOL 144 extras: rigid and elastic CL_alpha (per rad) and their ratio at q, and the
    divergence dynamic pressure (linear formulation, ``static_aeroelastic``; ``operators`` reused if given)."""
    from aeroelastic_components.stability.static_aeroelastic import StaticAeroelasticOperators

    ops = operators or StaticAeroelasticOperators(d, mach=point.mach, alpha_deg=point.alpha_deg)
    rigid, elastic = ops.lift_slope(), ops.lift_slope(q)
    div = ops.divergence(mode_shape=False)
    return {"CL_alpha_rigid": float(rigid), "CL_alpha_elastic": float(elastic),
            "CL_alpha_ratio": float(elastic / rigid), "q_divergence": float(div.q_div),
            "no_divergence_below": float(div.no_divergence_below), "divergence": div.text}


def result_validity(d, point, out, rigid=False, operators=None, factorisations=None):
    """The ``validity.Validity`` of a result dict of ``run_static`` (keys alpha_deg, q, max_rotation,
    tip_displacement; a non-converged one has none of the deformation): the divergence q of the design
    ``d`` at the point's Mach and the solved alpha, the rotation and tip translation against the limits."""
    from aeroelastic_components.stability import validity

    if rigid:
        return validity.assess(out.get("q", point.q), None, None, None, d.wing.semi_span, rigid=True)
    alpha = out.get("alpha_deg", point.alpha_deg)
    divergence = validity.divergence_of(d, point.mach, alpha, operators, factorisations)
    tip = out.get("tip_displacement")
    return validity.assess(out["q"], divergence, out.get("max_rotation"),
                           None if tip is None else float(np.linalg.norm(tip)), d.wing.semi_span)


def run_static(model, alpha_deg=None, mach=None, altitude=None, q=None, cant_deg=None, rigid=False,
               definition=None, divergence=False, lift=None, blas_threads=None, numba_threads=None,
               strict=False, fields=False):
    """Build and solve one static aeroelastic analysis of a checked model dict (``model_file``).

    Returns the results dict; ``converged`` is False (with ``message``) when the coupled solve
    did not converge, so a caller can report it and exit with an error. ``divergence=True`` adds
    the rigid/elastic lift slopes and the divergence dynamic pressure (``static_aeroelastic_extras``,
    at the solved alpha). ``lift`` (N, half model; or the model's flight.lift) trims alpha to it
    (``trimmed``, ``trim_iterations``). ``wall_time`` (s) covers building and solving the model
    in this process, imports excluded. The run holds the thread pools at
    ``thread_pools.choose(n_boxes, blas_threads, numba_threads)`` (BLAS at one thread unless the
    user's environment or ``blas_threads`` says otherwise) and restores them after.

    Validity flags (``stability.validity``): ``stable``, ``small_deflection`` (True / False / None
    = unknown), ``q_divergence`` (Pa, of the current design at the solved alpha), ``validity_reasons``;
    ``validity_time`` (s) is the extra cost of the divergence eigen-solution. With ``strict`` (or the
    flight point's ``strict``) a flag that is not True raises ``validity.ValidityError`` (a ValueError).
    ``fields=True`` adds ``fields``, the ``result_fields.PointFields`` of the solved point (for figures
    and ParaView files; not JSON).
    """
    d = definition or ModelDefinition.from_model(model)
    if cant_deg is not None:
        d = d.with_cant(cant_deg)
    point = flight_point(model, alpha_deg, mach, altitude, q, lift)
    policy = thread_pools.choose(d.n_boxes, blas=blas_threads, numba=numba_threads)
    with thread_pools.limited(policy):
        t0 = time.perf_counter()
        prob = build_problem(d, [point], rigid=rigid, geometry_partials=False, threads=None, analysis_only=True)
        converged, message = True, ""
        try:
            prob.run_model()
        except AnalysisError as err:
            converged, message = False, str(err)
        wall = time.perf_counter() - t0
        out = collect(prob, POINT, rigid) if converged else {}
        trimmed = point.lift_target is not None
        out.update(converged=converged, message=message, iterations=newton_iterations(prob, POINT),
                   wall_time=wall, rigid=rigid, altitude=point.altitude,
                   cant_deg=d.winglet.cant_deg if d.winglet is not None else None, trimmed=trimmed,
                   lift_target=point.lift_target, trim_iterations=trim_iterations(prob, POINT),
                   blas_threads=policy.blas, numba_threads=policy.numba)
        if fields and converged:
            from aeroelastic_components.app.result_fields import point_fields
            out["fields"] = point_fields(prob, POINT, rigid)
        ops = None
        reuse = point_factorisations(prob, POINT, d) if converged and not rigid else {}
        if divergence and converged and not rigid:
            from aeroelastic_components.stability.static_aeroelastic import StaticAeroelasticOperators
            ops = StaticAeroelasticOperators(d, mach=point.mach, alpha_deg=out["alpha_deg"], factorisations=reuse)
            out.update(static_aeroelastic_extras(d, replace(point, alpha_deg=out["alpha_deg"]), out["q"], ops))
        if "q" not in out:          # not converged: the flight q still decides stability
            out["q"] = float(prob.get_val(f"{POINT}.q", units="Pa")[0])
        t0 = time.perf_counter()
        valid = result_validity(d, point, out, rigid, ops, reuse)
        out.update(valid.as_dict(), validity_time=time.perf_counter() - t0)
    valid.check(strict or point.strict, "aeroelastic static")
    return out


def validity_lines(r):
    """The warning lines of a result whose validity flags are not all True (first in the summary)."""
    if r.get("stable") is True and r.get("small_deflection") is True:
        return []
    lines = [f"WARNING: stable: {flag_word(r.get('stable'))}, "
             f"small_deflection: {flag_word(r.get('small_deflection'))}"
             + (f" (divergence dynamic pressure {r['q_divergence']:.6g} Pa, flight q {r['q']:.6g} Pa)"
                if r.get("q_divergence") is not None else "")]
    lines += [f"WARNING: {reason}" for reason in r.get("validity_reasons", [])]
    return lines


def format_summary(r):
    """A readable summary of ``run_static``'s results (warnings of the validity flags first)."""
    warnings = validity_lines(r)
    if not r["converged"]:
        its = r["trim_iterations"] if r.get("trimmed") else r["iterations"]
        return "\n".join(warnings + [f"NOT CONVERGED after {its} {'trim ' if r.get('trimmed') else ''}iterations: "
                                     f"{r['message']}"])
    lines = warnings + [f"static aeroelastic analysis ({'rigid' if r['rigid'] else 'elastic'}): "
             f"{r['n_elements']} beam elements, {r['n_boxes']} boxes",
             f"  alpha {r['alpha_deg']:.3f} deg"
             + (f" (trimmed to lift {r['lift_target']:.1f} N)" if r["trimmed"] else "")
             + f", Mach {r['mach']:.3f}, q {r['q']:.2f} Pa"
             + (f", cant {r['cant_deg']:.1f} deg" if r["cant_deg"] is not None else ""),
             f"  CL {r['CL']:.5f}   CDi {r['CDi']:.6f}   CM {r['CM']:.5f}   lift {r['lift']:.1f} N (half model)"]
    if r["hinge_moment"] is not None:
        lines.append(f"  winglet normal force {r['winglet_normal_force']:.1f} N   hinge moment "
                     f"{r['hinge_moment']:.2f} N m (+ folds the winglet up)")
    if not r["rigid"]:
        tip = r["tip_displacement"]
        lines += [f"  tip displacement [{tip[0]:.4g}, {tip[1]:.4g}, {tip[2]:.4g}] m   max translation "
                  f"{r['max_translation']:.4g} m   max rotation {r['max_rotation']:.4g} rad",
                  f"  max von Mises {r['max_von_mises'] / 1e6:.2f} MPa   KS failure index {r['failure']:.3f} "
                  f"(<= 0 safe)   root bending moment {r['root_bending_moment'] / 1e3:.1f} kN m"]
    if "divergence" in r:
        lines.append(f"  CL_alpha rigid {r['CL_alpha_rigid']:.4f} /rad, elastic {r['CL_alpha_elastic']:.4f} /rad, "
                     f"ratio {r['CL_alpha_ratio']:.5f};  {r['divergence']}")
    if "stable" in r:
        q_div = f", divergence q {r['q_divergence']:.6g} Pa" if r.get("q_divergence") is not None else ""
        lines.append(f"  stable: {flag_word(r['stable'])}{q_div}, "
                     f"small_deflection: {flag_word(r['small_deflection'])}")
    if r["trimmed"]:
        lines.append(f"  trim converged in {r['trim_iterations']} Newton step(s) around the coupled loop, "
                     f"{r['wall_time']:.3f} s")
    else:
        lines.append(f"  converged in {r['iterations']} Newton iteration(s), {r['wall_time']:.3f} s")
    return "\n".join(lines)


def plot_static(r, out_dir):
    """PNG of the total translation and rotation along the beam; returns the paths."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    axes[0].plot(r["s"], r["translation"])
    axes[0].set_ylabel("total translation (m)")
    axes[1].plot(r["s"], r["rotation"])
    axes[1].set_ylabel("total rotation (rad)")
    axes[1].set_xlabel("arc length along the beam s (m)")
    axes[0].set_title(f"alpha {r['alpha_deg']:.1f} deg, q {r['q']:.0f} Pa")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    path = out_dir / "deformation.png"
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return [path]
