"""Element algebra shared by every formulation of the planar ANCF beam.

Everything here follows the seed paper (Escalona, Mayo, Dominguez), equation numbers as in
docs/formulation.md: shape functions S (Eq. 2), nodal vector e (Eq. 3-4), mass matrix (Eq. 7-8).

Formulations do not see e directly. They see the reduced vector

    rho = (d_x, d_y, sO_x, sO_y, sA_x, sA_y),   d = r_A - r_O,  s_O = r'(0),  s_A = r'(l),

because every strain measure is invariant under rigid translation. Working in rho keeps the
positions' large absolute values out of the strain arithmetic (no cancellation between
N1' r_O and N3' r_A), and the Hessian with respect to e is a sign pattern of the 6 x 6
Hessian with respect to rho (21 unique entries instead of 36).
"""

import sympy as sp
from sympy.integrals.quadrature import gauss_legendre

xi = sp.Symbol("xi", real=True)
l = sp.Symbol("l", positive=True)

#: Nodal coordinates e[0..7] (the paper's e1..e8).
e = sp.Matrix(sp.symbols("e0:8", real=True))

#: Reduced coordinates (see module docstring).
rho = sp.Matrix(sp.symbols("d_x d_y sO_x sO_y sA_x sA_y", real=True))
d = sp.Matrix(rho[0:2])
s_O = sp.Matrix(rho[2:4])
s_A = sp.Matrix(rho[4:6])

#: rho as a function of e: the only place e enters the elastic kernels.
RHO_OF_E = [e[4] - e[0], e[5] - e[1], e[2], e[3], e[6], e[7]]

#: e[k] maps to (index into rho, sign): d/de of a rho-function is sign * d/drho.
E_TO_RHO = [(0, -1), (1, -1), (2, 1), (3, 1), (0, 1), (1, 1), (4, 1), (5, 1)]

# Hermite functions of Eq. 2.
N1 = 1 - 3 * xi**2 + 2 * xi**3
N2 = l * (xi - 2 * xi**2 + xi**3)
N3 = 3 * xi**2 - 2 * xi**3
N4 = l * (xi**3 - xi**2)


def shape_matrix():
    """S(xi), the 2 x 8 matrix of Eq. 2 with r(x) = S(x/l) e."""
    S = sp.zeros(2, 8)
    for k, N in enumerate((N1, N2, N3, N4)):
        S[0, 2 * k] = N
        S[1, 2 * k + 1] = N
    return S


def d_dx(expr, order=1):
    """Derivative with respect to the reference coordinate x = l * xi."""
    return sp.diff(expr, xi, order) / l**order


def slope(xi_value=None):
    """r'(x) in reduced coordinates: r' = N3' d + N2' s_O + N4' s_A (exact since N1 + N3 = 1)."""
    r1 = d_dx(N3) * d + d_dx(N2) * s_O + d_dx(N4) * s_A
    return r1 if xi_value is None else r1.subs(xi, xi_value)


def curvature_vector(xi_value=None):
    """r''(x) in reduced coordinates: r'' = N3'' d + N2'' s_O + N4'' s_A."""
    r2 = d_dx(N3, 2) * d + d_dx(N2, 2) * s_O + d_dx(N4, 2) * s_A
    return r2 if xi_value is None else r2.subs(xi, xi_value)


def mass_matrix_per_unit_mass():
    """M / m with m = rhoA * l: exact integral of S^T S over xi in [0, 1] (Eq. 7)."""
    S = shape_matrix()
    M = (S.T * S).applyfunc(lambda f: sp.integrate(sp.expand(f), (xi, 0, 1)))
    _assert_equals_paper_mass(M)
    return M


def _assert_equals_paper_mass(M):
    R = sp.Rational
    upper = {
        (0, 0): R(13, 35), (0, 2): R(11, 210) * l, (0, 4): R(9, 70), (0, 6): -R(13, 420) * l,
        (2, 2): l**2 / 105, (2, 4): R(13, 420) * l, (2, 6): -l**2 / 140,
        (4, 4): R(13, 35), (4, 6): -R(11, 210) * l, (6, 6): l**2 / 105,
    }
    paper = sp.zeros(8, 8)
    for (i, j), v in upper.items():
        for shift in (0, 1):  # x and y blocks are identical
            paper[i + shift, j + shift] = v
            paper[j + shift, i + shift] = v
    difference = (M - paper).applyfunc(sp.simplify)
    assert difference == sp.zeros(8, 8), "derived mass matrix differs from Eq. 8"


def distributed_load_vector():
    """Consistent nodal vector of a constant load q per unit length: l * int_0^1 S^T q dxi."""
    qx, qy = sp.symbols("q_x q_y", real=True)
    Q = (l * shape_matrix().T * sp.Matrix([qx, qy])).applyfunc(
        lambda f: sp.factor(sp.integrate(sp.expand(f), (xi, 0, 1))))
    expected = l * sp.Matrix([qx / 2, qy / 2, qx * l / 12, qy * l / 12,
                              qx / 2, qy / 2, -qx * l / 12, -qy * l / 12])
    assert (Q - expected).applyfunc(sp.simplify) == sp.zeros(8, 1)
    return (qx, qy), Q


def gauss_legendre_unit(n):
    """n-point Gauss-Legendre nodes and weights on [0, 1], 20 significant digits."""
    x, w = gauss_legendre(n, 20)
    return [(sp.Float((xk + 1) / 2, 20), sp.Float(wk / 2, 20)) for xk, wk in zip(x, w)]


def _integral_floats_exact(expr):
    """Quadrature coefficients as the doubles they become: whole numbers exact (1.0 * x -> x),
    the rest rounded to double, so equal coefficients are equal symbols for CSE."""
    return expr.xreplace({f: sp.Integer(int(f)) if f == int(f) else sp.Float(float(f), 17)
                          for f in expr.atoms(sp.Float)})


class Term:
    """One piece of the strain energy, U_term = 1/2 (z - z0)^T W (z - z0), with

    p = B rho   the term's inputs, linear in rho (slope and r'' at a Gauss point, or rho),
    z = z(p)    its strain measures (nonlinear), z0 their reference values,
    W           a constant weight matrix (stiffness times quadrature weight times length).
    """

    def __init__(self, p_of_rho, strains, W, z0=None):
        self.p_of_rho = [_integral_floats_exact(sp.expand(v)) for v in p_of_rho]
        self.strains = strains  # callable: list of p symbols -> list of z expressions
        self.W = sp.Matrix(W)
        self.z0 = sp.Matrix(z0 if z0 is not None else [0] * self.W.rows)
        for v in self.p_of_rho:
            for r in rho:
                assert not sp.diff(v, r).has(*rho), "Term inputs must be linear in rho"


class Derivation:
    """Energy, gradient and Hessian with respect to rho in structured stages.

    Stage 1, strains: z, J = dz/dp and Z = d2z/dp2 at every term, as expressions in p.
    Stage 2, quadratic forms in symbols for stage 1: with sigma = W (z - z0),
        U = 1/2 sum (z - z0)^T sigma,   grad_rho = sum B^T J^T sigma,
        hess_rho = sum B^T (J^T W J + sum_k sigma_k Z_k) B.
    For the Hessian, a term whose inputs are not rho itself first gets its local force
    J^T sigma and local stiffness J^T W J + sum_k sigma_k Z_k as symbols (local_definitions,
    a stage of its own), and only these are mapped through the constant B: the mapping is
    then a short linear combination per entry instead of products of strain derivatives
    spread over every entry (15-17 % fewer operations for the Gauss formulations).
    The emitter runs CSE on each stage, so the code keeps this structure instead of
    differentiating an expanded energy.

    The same stages give the energy as a sum of squares, U = 1/2 |r|^2 with the strain
    residuals r = L^T (z - z0) (W = L L^T) and dr/drho = L^T J B: the form in which a
    Gauss-Newton solver (Ceres) sees the material stiffness without squaring K.
    """

    def __init__(self, terms):
        self.p_definitions = []  # (symbol, expression in rho), shared between terms
        self.strain_definitions = {"energy": [], "gradient": [], "hessian": []}
        self.local_definitions = []  # (symbol, expression in stage-1 symbols), Hessian only
        self.energy = sp.Integer(0)
        self.grad = sp.zeros(6, 1)
        self.grad_local = sp.zeros(6, 1)  # the same gradient, through the local forces
        self.hess = sp.zeros(6, 6)
        self.residuals = []      # strain residuals, in z symbols
        self.residual_rows = []  # their gradients with respect to rho (6 entries each)
        seen = {}
        for t, term in enumerate(terms):
            p = []
            for v in term.p_of_rho:
                if v not in seen:
                    seen[v] = sp.Symbol(f"p{len(seen)}", real=True)
                    self.p_definitions.append((seen[v], v))
                p.append(seen[v])
            B = sp.Matrix([[sp.diff(v, r) for r in rho] for v in term.p_of_rho])
            z_expr = list(term.strains(p))
            n = len(z_expr)
            z = sp.Matrix([self._strain("energy", f"z{t}_{k}", z_expr[k]) for k in range(n)])
            J = sp.Matrix(n, len(p), lambda k, i: self._strain(
                "gradient", f"J{t}_{k}_{i}", sp.diff(z_expr[k], p[i])))
            sigma = term.W * (z - term.z0)
            root = term.W.cholesky(hermitian=False).T  # L^T
            r = root * (z - term.z0)
            dr = root * J * B
            for k in range(n):
                self.residuals.append(sp.expand(r[k]))
                self.residual_rows.append([dr[k, i] for i in range(6)])
            self.energy += ((z - term.z0).T * sigma)[0] / 2
            self.grad += B.T * J.T * sigma
            mapped = B != sp.eye(len(rho))
            force = J.T * sigma
            if mapped:
                force = sp.Matrix(len(p), 1, lambda i, _: self._local(f"G{t}_{i}", force[i]))
            self.grad_local += B.T * force
            curvature = J.T * term.W * J
            for k in range(n):
                Z = sp.Matrix(len(p), len(p), lambda i, j: self._strain(
                    "hessian", f"Z{t}_{k}_{min(i, j)}_{max(i, j)}",
                    sp.diff(z_expr[k], p[min(i, j)], p[max(i, j)]), unique=(i <= j)))
                curvature += sigma[k] * Z
            if mapped:
                curvature = sp.Matrix(len(p), len(p), lambda i, j: self._local(
                    f"H{t}_{min(i, j)}_{max(i, j)}", curvature[min(i, j), max(i, j)], unique=(i <= j)))
            self.hess += B.T * curvature * B

    def _local(self, name, expr, unique=True):
        """A symbol for a nonzero local force or stiffness entry (0 stays 0), recorded once."""
        if expr == 0:
            return sp.Integer(0)
        symbol = sp.Symbol(name, real=True)
        if unique:
            self.local_definitions.append((symbol, expr))
        return symbol

    def _strain(self, stage, name, expr, unique=True):
        """A symbol for a nonzero stage-1 quantity (0 stays 0), recorded once."""
        if expr == 0:
            return sp.Integer(0)
        symbol = sp.Symbol(name, real=True)
        if unique:
            self.strain_definitions[stage].append((symbol, expr))
        return symbol


def energy_in_e(terms):
    """The energy of `terms` written directly in the nodal coordinates e, with no structure
    kept: p = B rho(e) substituted into the strains. For the benchmark-only reference kernels
    that SymPy differentiates as a whole (generate.py, EXPANDED)."""
    of_e = dict(zip(rho, RHO_OF_E))
    U = sp.Integer(0)
    for term in terms:
        p = [sp.expand(v.xreplace(of_e)) for v in term.p_of_rho]
        z = sp.Matrix(term.strains(p)) - term.z0
        U += (z.T * term.W * z)[0] / 2
    return U
