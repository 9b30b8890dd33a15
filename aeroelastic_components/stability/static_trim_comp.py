"""StaticTrim: the trimmed linear static aeroelastic state of a ``StaticTrimModel`` as an OpenMDAO implicit component.

States and residuals (all linear in the states; module docstring of free_flying_trim for the operators):

    gamma (n_b,)       R = A gamma - W_v x - (w_jig - incidence) - C_l u_l
    u_l (n_l,)         R = K_ll u_l - q B_l gamma - L_l x                 (SUPORT-relative structure)
    x_free (n_r,)      R = D^T (q B gamma + L x)                           (rigid-body equations)

and ``TrimFunctionals`` (explicit): coefficients = C gamma (CX, CZ, CMY; full span also CY, CMX, CMZ),
hinge_moments = q H gamma (one per control).

with x = [fixed inputs, x_free, 1] in the model's variable order. Inputs: q, each fixed trim variable
(a scalar input of its label), incidence (n_b,) rad. Partials analytic (exact: the residuals are
bilinear in q and gamma); solve_nonlinear is the kernel's direct trim, solve_linear block elimination
on the kernel's own factors (``StaticTrim.solve_linear``), so a right-hand side costs one box-space
solve (a back-substitution, or GMRES on the AIC LU above the kernel's dense_below) and two K_ll ones.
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
        self._K = self._Kll.tocoo()
        self._Bl = m.B_l.tocoo()
        self._Cl = m.C_l.tocoo()

    def setup_partials(self):
        m = self.options["model"]
        ar = np.arange(m.n_boxes)
        self.declare_partials("gamma", "gamma")
        self.declare_partials("gamma", "u_l", rows=self._Cl.row, cols=self._Cl.col, val=-self._Cl.data)
        self.declare_partials("gamma", "incidence", rows=ar, cols=ar, val=1.0)
        self.declare_partials("u_l", "u_l", rows=self._K.row, cols=self._K.col, val=self._K.data)
        self.declare_partials("u_l", "gamma", rows=self._Bl.row, cols=self._Bl.col)
        self.declare_partials("u_l", "q")
        for v, j in zip(self._fixed, self._jx):
            self._constant("gamma", v, -m.W[:, j:j + 1])
            self._constant("u_l", v, -m.L[m.l_q, j:j + 1])
        if m.n_r:
            self._constant("gamma", "x_free", -m.W[:, self._jf])
            self._constant("u_l", "x_free", -m.L[m.l_q][:, self._jf])
            self.declare_partials("x_free", "gamma")
            self.declare_partials("x_free", "q")
            self._constant("x_free", "x_free", m.D_sup.T @ m.L[:, self._jf])
            for v, j in zip(self._fixed, self._jx):
                self._constant("x_free", v, m.D_sup.T @ m.L[:, j:j + 1])

    def _constant(self, of, wrt, val):
        """Declare a constant partial unless it is exactly zero (OpenMDAO warns on declared zeros)."""
        if np.any(val != 0.0):
            self.declare_partials(of, wrt, val=val)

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

    def linearize(self, inputs, outputs, partials):
        m = self.options["model"]
        q, g = inputs["q"][0], outputs["gamma"]
        partials["gamma", "gamma"] = m.A
        partials["u_l", "gamma"] = -q * self._Bl.data
        partials["u_l", "q"] = -(m.B_l @ g)[:, None]
        if m.n_r:
            partials["x_free", "gamma"] = q * self._DB
            partials["x_free", "q"] = (self._DB @ g)[:, None]
        gamma_e, qcols, _ = m.columns(q)                   # the kernel's restrained columns (cached per q)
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

    Take the responses from here, not from StaticTrim's states: OpenMDAO's relevance graph links a
    component's inputs to all its outputs but not its outputs to each other, so a state of the implicit
    component that feeds no response (u_l under a response on x_free alone) would have its right-hand
    side dropped from the coupled linear solve; this component reads all three states.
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
