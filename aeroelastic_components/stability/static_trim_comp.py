"""StaticTrim: the trimmed linear static aeroelastic state of a ``StaticTrimModel`` as an OpenMDAO implicit component.

States and residuals (all linear in the states; module docstring of free_flying_trim for the operators):

    gamma (n_b,)       R = A gamma - W_v x - (w_jig - incidence) - C_l u_l
    u_l (n_l,)         R = K_ll u_l - q B_l gamma - L_l x                 (SUPORT-relative structure)
    x_free (n_r,)      R = D^T (q B gamma + L x)                           (rigid-body equations)

and ``TrimFunctionals`` (explicit): coefficients = C gamma (CX, CZ, CMY; full span also CY, CMX, CMZ),
hinge_moments = q H gamma (one per control).

with x = [fixed inputs, x_free, 1] in the model's variable order. Inputs: q, each fixed trim variable
(a scalar input of its label), incidence (n_b,) rad. Partials analytic and matrix free
(``StaticTrim.apply_linear``; exact: the residuals are bilinear in q and gamma); solve_nonlinear is the
kernel's direct trim, solve_linear block elimination on the kernel's own factors
(``StaticTrim.solve_linear``), so a right-hand side costs one box-space solve (a back-substitution, or
GMRES on the AIC LU above the kernel's dense_below) and two K_ll ones.
"""
import numpy as np
import openmdao.api as om

from aeroelastic_components.stability.free_flying_trim import COEFFICIENTS, StaticTrimModel


class StaticTrim(om.ImplicitComponent):
    """Trimmed free-flying (or restrained) static aeroelastic state; options: model, free (labels)."""

    def initialize(self):
        self.options.declare("model", types=StaticTrimModel, desc="the kernel (operators at its Mach number)")
        self.options.declare("free", types=tuple, desc="free trim variables (as many as SUPORT dofs)")

    def setup(self):
        m = self.options["model"]
        free = self.options["free"]
        if len(free) != m.n_r or any(f not in m.variables for f in free):
            raise ValueError(f"StaticTrim: free must be {m.n_r} of {m.variables}, got {free}")
        self._fixed = tuple(v for v in m.variables if v not in free)
        self._jf = [m.variables.index(v) for v in free]
        self._jx = [m.variables.index(v) for v in self._fixed]
        n_b, n_l = m.n_boxes, m.l_q.size
        self.add_input("q", val=1.0, desc="dynamic pressure (the model's pressure unit)")
        for v in self._fixed:
            self.add_input(v, val=0.0, desc="fixed trim variable (rad, rate, acceleration, as the kernel)")
        self.add_input("incidence", val=np.array(m.incidence), desc="box incidence, rad, positive as ANGLEA")
        self.add_output("gamma", shape=n_b, desc="circulation / V")
        self.add_output("u_l", shape=n_l, desc="structural dofs relative to the SUPORT (FrameModel q, l-set)")
        if m.n_r:
            self.add_output("x_free", shape=m.n_r, desc="free trim variables")
        self._DB = np.asarray((m.B.T @ m.D_sup).T)                          # D^T B (n_r, n_b)
        self._Kll = m.frame.K_qq[m.l_q][:, m.l_q].tocsr()
        self._Ll = m.L[m.l_q]                                               # (n_l, n_var + 1)
        self._DL = m.D_sup.T @ m.L                                          # D^T L (n_r, n_var + 1)

    def _x(self, inputs, outputs):
        m = self.options["model"]
        x = np.zeros(len(m.variables) + 1, dtype=outputs["gamma"].dtype)
        x[-1] = 1.0
        for v, j in zip(self._fixed, self._jx):
            x[j] = inputs[v][0]
        if m.n_r:
            x[self._jf] = outputs["x_free"]
        return x

    def apply_nonlinear(self, inputs, outputs, residuals):
        m = self.options["model"]
        q, g, ul = inputs["q"][0], outputs["gamma"], outputs["u_l"]
        x = self._x(inputs, outputs)
        w = m.W @ x + m.incidence - inputs["incidence"]
        residuals["gamma"] = m.A @ g - w - m.C_l @ ul
        residuals["u_l"] = self._Kll @ ul - q * (m.B_l @ g) - m.L[m.l_q] @ x
        if m.n_r:
            residuals["x_free"] = q * (self._DB @ g) + m.D_sup.T @ (m.L @ x)

    def solve_nonlinear(self, inputs, outputs):
        m = self.options["model"]
        res = m.solve(inputs["q"][0], {v: inputs[v][0] for v in self._fixed}, self.options["free"],
                      incidence=inputs["incidence"])
        outputs["gamma"] = res.gamma
        outputs["u_l"] = res.q_dofs[m.l_q]
        if m.n_r:
            outputs["x_free"] = [res.values[v] for v in self.options["free"]]

    def apply_linear(self, inputs, outputs, d_inputs, d_outputs, d_residuals, mode):
        """Jacobian-vector products of the residuals (matrix free: OpenMDAO then keeps every state
        dependent on every input in its relevance graph, as the coupled residuals make them; with declared
        partials it would link only the pairs declared, and drop e.g. the incidence -> x_free path).

            dR_gamma = A dgamma - C_l du_l - W_f dx_free - W_v dv + d incidence
            dR_u     = K_ll du_l - q B_l dgamma - dq B_l gamma - L_lf dx_free - L_lv dv
            dR_x     = q D^T B dgamma + dq D^T B gamma + D^T L_f dx_free + D^T L_v dv

        (v: the fixed trim-variable inputs, f: the free ones)."""
        m = self.options["model"]
        q, g = inputs["q"][0], outputs["gamma"]
        jf, n_r = self._jf, m.n_r
        B_g, DB_g = m.B_l @ g, self._DB @ g
        fixed = [(v, j) for v, j in zip(self._fixed, self._jx) if v in d_inputs]
        if mode == "fwd":
            dg, du = d_outputs["gamma"], d_outputs["u_l"]
            r_g = m.A @ dg - m.C_l @ du
            r_u = self._Kll @ du - q * (m.B_l @ dg)
            if n_r:
                r_x = q * (self._DB @ dg)
                dx = d_outputs["x_free"]
                r_g -= m.W[:, jf] @ dx
                r_u -= self._Ll[:, jf] @ dx
                r_x += self._DL[:, jf] @ dx
            if "incidence" in d_inputs:
                r_g += d_inputs["incidence"]
            if "q" in d_inputs:
                r_u -= d_inputs["q"][0] * B_g
                if n_r:
                    r_x += d_inputs["q"][0] * DB_g
            for v, j in fixed:
                r_g -= m.W[:, j] * d_inputs[v][0]
                r_u -= self._Ll[:, j] * d_inputs[v][0]
                if n_r:
                    r_x += self._DL[:, j] * d_inputs[v][0]
            d_residuals["gamma"] += r_g
            d_residuals["u_l"] += r_u
            if n_r:
                d_residuals["x_free"] += r_x
        else:
            r_g, r_u = d_residuals["gamma"], d_residuals["u_l"]
            r_x = d_residuals["x_free"] if n_r else np.zeros(0)
            d_outputs["gamma"] += m.A.T @ r_g - q * (m.B_l.T @ r_u) + q * (self._DB.T @ r_x)
            d_outputs["u_l"] += self._Kll.T @ r_u - m.C_l.T @ r_g
            if n_r:
                d_outputs["x_free"] += -m.W[:, jf].T @ r_g - self._Ll[:, jf].T @ r_u + self._DL[:, jf].T @ r_x
            if "incidence" in d_inputs:
                d_inputs["incidence"] += r_g
            if "q" in d_inputs:
                d_inputs["q"] += -(B_g @ r_u) + DB_g @ r_x
            for v, j in fixed:
                d_inputs[v] += -(m.W[:, j] @ r_g) - self._Ll[:, j] @ r_u + self._DL[:, j] @ r_x

    def linearize(self, inputs, outputs, jacobian):
        """The kernel's restrained columns of the free variables at this q, for solve_linear."""
        m = self.options["model"]
        q = inputs["q"][0]
        gamma_e, qcols, _ = m.columns(q)                   # cached per q in the kernel
        self._lin = (q, gamma_e[:, self._jf], qcols[m.l_q][:, self._jf],
                     m.rigid_body_equations(q, gamma_e)[:, self._jf])

    def solve_linear(self, d_outputs, d_residuals, mode):
        """The state Jacobian solved by block elimination on the kernel's factors (``respond`` /
        ``respond_adjoint``: the AIC LU, the K_ll LU, the aeroelastic LU or GMRES), per right-hand side:

            fwd: (G0, U0) = respond(r_gamma, r_u);  J_f dx = r_x - q D^T B G0;  (dgamma, du) = (G0, U0) + (G_f, U_f) dx
            rev: its transpose, x_bar = J_f^-T (s_x + G_f^T s_gamma + U_f^T s_u) on d_residuals["x_free"],
                 (d_residuals["gamma"], d_residuals["u_l"]) = respond_adjoint(s_gamma - q (D^T B)^T x_bar, s_u)

        with (G_f, U_f) the restrained columns of the free variables and J_f = D^T (q B G_f + L_f) the
        reduced trim Jacobian (module docstring of free_flying_trim)."""
        m = self.options["model"]
        q, G_f, U_f, J_f = self._lin
        lq = m.l_q
        if mode == "fwd":
            r_u = np.zeros(m.frame.n_q)
            r_u[lq] = d_residuals["u_l"]
            g0, u0 = m.respond(q, d_residuals["gamma"], r_u)
            g0, u0 = g0[:, 0], u0[lq, 0]
            if m.n_r:
                dx = np.linalg.solve(J_f, d_residuals["x_free"] - q * (self._DB @ g0))
                g0, u0 = g0 + G_f @ dx, u0 + U_f @ dx
                d_outputs["x_free"] = dx
            d_outputs["gamma"] = g0
            d_outputs["u_l"] = u0
        else:
            s_g, s_u = d_outputs["gamma"], d_outputs["u_l"]
            if m.n_r:
                x_bar = np.linalg.solve(J_f.T, d_outputs["x_free"] + G_f.T @ s_g + U_f.T @ s_u)
                s_g = s_g - q * (self._DB.T @ x_bar)
                d_residuals["x_free"] = x_bar
            q_bar = np.zeros(m.frame.n_q)
            q_bar[lq] = s_u
            w_bar, l_bar = m.respond_adjoint(q, s_g, q_bar)
            d_residuals["gamma"] = w_bar[:, 0]
            d_residuals["u_l"] = l_bar[lq, 0]


class TrimFunctionals(om.ExplicitComponent):
    """The responses of a StaticTrim: coefficients = C gamma (at the model's reference values), hinge_moments
    = q H gamma, u = T_l u_l (6 n,) grid displacements relative to the SUPORT, trim_values (every trim
    variable, model order: the fixed inputs and x_free).
    """

    def initialize(self):
        self.options.declare("model", types=StaticTrimModel)
        self.options.declare("free", types=tuple, desc="the StaticTrim's free trim variables")

    def setup(self):
        m = self.options["model"]
        free = self.options["free"]
        self._coef = m.coefficient_names()
        self._C = m.coefficient_rows()[[COEFFICIENTS.index(c) for c in self._coef]]
        self._H = m.hinge_moment_rows()
        self._fixed = [v for v in m.variables if v not in free]
        self.add_input("q", val=1.0, desc="dynamic pressure")
        for v in self._fixed:
            self.add_input(v, val=0.0, desc="fixed trim variable")
        self.add_input("gamma", shape=m.n_boxes, desc="circulation / V")
        self.add_input("u_l", shape=m.l_q.size, desc="structural dofs relative to the SUPORT (l-set)")
        if m.n_r:
            self.add_input("x_free", shape=m.n_r, desc="free trim variables")
        self.add_output("coefficients", shape=len(self._coef), desc=f"{self._coef}")
        self.add_output("trim_values", shape=len(m.variables), desc=f"{m.variables}")
        self.add_output("u", shape=m.frame.graph.n_dof, desc="grid displacements (6 per grid)")
        self.declare_partials("coefficients", "gamma", val=self._C)
        Tl = m.frame.T[:, m.l_q].tocoo()
        self._Tl = Tl.tocsr()
        self.declare_partials("u", "u_l", rows=Tl.row, cols=Tl.col, val=Tl.data)
        for k, v in enumerate(m.variables):
            if v in self._fixed:
                self.declare_partials("trim_values", v, rows=[k], cols=[0], val=1.0)
        if m.n_r:
            jf = [m.variables.index(v) for v in free]
            self.declare_partials("trim_values", "x_free", rows=jf, cols=np.arange(m.n_r), val=1.0)
        if m.controls:
            self.add_output("hinge_moments", shape=len(m.controls), desc="hinge moments (force x length)")
            self.declare_partials("hinge_moments", ["gamma", "q"])

    def compute(self, inputs, outputs):
        m = self.options["model"]
        outputs["coefficients"] = self._C @ inputs["gamma"]
        outputs["u"] = self._Tl @ inputs["u_l"]
        vals = {v: inputs[v][0] for v in self._fixed}
        vals.update(zip(self.options["free"], inputs["x_free"] if m.n_r else ()))
        outputs["trim_values"] = [vals[v] for v in m.variables]
        if m.controls:
            outputs["hinge_moments"] = inputs["q"][0] * (self._H @ inputs["gamma"])

    def compute_partials(self, inputs, partials):
        if self.options["model"].controls:
            partials["hinge_moments", "gamma"] = inputs["q"][0] * self._H
            partials["hinge_moments", "q"] = (self._H @ inputs["gamma"])[:, None]
