"""Stability and control derivatives as Nastran SOL 144 prints them: rigid, elastic restrained, elastic unrestrained.

From the restrained columns of a ``free_flying_trim.StaticTrimModel`` (one per extra point x_j and the
constant one, 'INTERCEPT'), with the coefficient rows C (CX, CZ, CMY; full span also CY, CMX, CMZ) over the
circulation at unit q:

    rigid                 C A^-1 W_j                              (u = 0; zero for the accelerations)
    elastic restrained    C Gamma_j   (the structure held at its SUPORT / SPC dofs, loaded by q and, for
                                       URDDk, by its inertial load: an aero change per unit acceleration)
    elastic unrestrained  C Gamma_j - C Gamma_a J_aa^-1 J_aj      (the accelerations a follow the loads:
                                       J = D^T f per column, the rigid-body equations; MSC Nastran
                                       Aeroelastic Analysis User's Guide, static aeroelasticity: the
                                       unrestrained derivatives are those of the inertia-relief solution)

so unrestrained derivatives w.r.t. the accelerations are zero (they are not independent there). Units:
per rad (ANGLEA, SIDES, controls), per unit of the non-dimensional rates (PITCH = omega_y c / 2V, ROLL,
YAW = omega b / 2V), per ``acceleration_unit`` of URDDk (1: per model length/time^2; g: per g, as a deck
with AUNITS prints them).
"""
from dataclasses import dataclass

import numpy as np

from aeroelastic_components.stability.free_flying_trim import TrimSingularError, COEFFICIENTS, check_q

KINDS = ("rigid", "elastic_restrained", "elastic_unrestrained")


@dataclass(frozen=True)
class DerivativeTables:
    """tables {kind in KINDS: {coefficient: {variable or 'INTERCEPT': value}} or None (no SUPORT: no
    unrestrained table)}, at dynamic pressure q and Mach number mach."""
    q: float
    mach: float
    tables: dict

    def as_dict(self):
        """{kind: {coefficient: {label: value}}} without the None tables (the shape of ``--json``)."""
        return {k: v for k, v in self.tables.items() if v is not None}

    def format(self):
        """The tables as text, one row per coefficient, one column per variable."""
        lines = []
        for kind, table in self.as_dict().items():
            cols = list(next(iter(table.values())).keys())
            lines.append(f"{kind.upper().replace('_', ' ')} (q = {self.q:.6g}, M = {self.mach:.4g})")
            lines.append(" " * 6 + "".join(f"{c:>14}" for c in cols))
            lines += [f"{coef:<6}" + "".join(f"{row[c]:14.6e}" for c in cols) for coef, row in table.items()]
            lines.append("")
        return "\n".join(lines)


def table_arrays(model, q, acceleration_unit=1.0, q_derivative=False):
    """The three tables of a StaticTrimModel at q as arrays (n_coefficients, n_variables + 1): {kind: array
    or None}, rows ``model.coefficient_names()``, columns ``model.variables`` + ('INTERCEPT',); with
    q_derivative also {kind: d array / dq} (rigid: zeros, it does not depend on q).

    d/dq (the module docstring's formulas differentiated; S = A - q X, X = C_l K_ll^-1 B_l):
        S Gamma = R             ->  dGamma = S^-1 X Gamma           (``respond`` on the loads B Gamma)
        J = D^T (q B Gamma + L) ->  dJ = D^T (B Gamma + q B dGamma)
        J_aa da = -J            ->  d(da) = -J_aa^-1 (dJ + dJ_aa da)
    """
    q = check_q(q)
    if not (np.isfinite(acceleration_unit) and acceleration_unit > 0):
        raise ValueError(f"acceleration_unit must be a finite number > 0 (model length/time^2), got "
                         f"{acceleration_unit!r}")
    gamma_e, _, gamma_r = model.columns(q)
    rows = model.coefficient_rows()[[COEFFICIENTS.index(n) for n in model.coefficient_names()]]
    ia = [model.variables.index(a) for a in model.accelerations]
    rigid = rows @ gamma_r
    rigid[:, ia] = 0.0                                  # no aero without deformation
    restrained = rows @ gamma_e
    out = {"rigid": rigid, "elastic_restrained": restrained, "elastic_unrestrained": None}
    if q_derivative:
        d_gamma = model.respond(q, np.zeros_like(gamma_e), model.B @ gamma_e)[0]
        d_restrained = rows @ d_gamma
        d_out = {"rigid": np.zeros_like(rigid), "elastic_restrained": d_restrained, "elastic_unrestrained": None}
    if model.n_r:
        J = model.rigid_body_equations(q, gamma_e)
        Jaa = J[:, ia]
        s = np.linalg.svd(Jaa, compute_uv=False)
        if not s[-1] > 1e-12 * s[0]:
            raise TrimSingularError(f"q = {q:.6g}: the accelerations cannot balance the loads (singular rigid-body "
                                    f"equations, singular values {s}): the unrestrained derivatives are undefined")
        da = -np.linalg.solve(Jaa, J)                   # accelerations per column (-I on the URDD columns)
        unrestrained = restrained + restrained[:, ia] @ da
        unrestrained[:, ia] = 0.0
        out["elastic_unrestrained"] = unrestrained
        if q_derivative:
            dJ = model.D_sup.T @ (model.B @ (gamma_e + q * d_gamma))
            d_da = -np.linalg.solve(Jaa, dJ + dJ[:, ia] @ da)
            d_unrestrained = d_restrained + d_restrained[:, ia] @ da + restrained[:, ia] @ d_da
            d_unrestrained[:, ia] = 0.0
            d_out["elastic_unrestrained"] = d_unrestrained
    scale = np.ones(len(model.variables) + 1)
    scale[ia] = acceleration_unit
    out = {k: None if v is None else v * scale for k, v in out.items()}
    if not q_derivative:
        return out
    return out, {k: None if v is None else v * scale for k, v in d_out.items()}


def derivative_tables(model, q, acceleration_unit=1.0):
    """``DerivativeTables`` of a StaticTrimModel at dynamic pressure q (the model's pressure unit)."""
    q = check_q(q)
    out = table_arrays(model, q, acceleration_unit)
    names = model.coefficient_names()
    labels = model.variables + ("INTERCEPT",)
    tables = {k: None if v is None else {n: {lab: float(v[i, j]) for j, lab in enumerate(labels)}
                                         for i, n in enumerate(names)} for k, v in out.items()}
    return DerivativeTables(q=q, mach=model.mach, tables=tables)
