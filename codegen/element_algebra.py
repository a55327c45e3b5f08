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
from sympy.integrals.quadrature import gauss_legendre, gauss_lobatto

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

#: Coordinates of the Gauss terms, reached from rho in three linear steps (each undone by one
#: stage when gradient and Hessian are mapped back): the slopes' sum s_s and difference s_d;
#: u = d/l and their mean s_m = s_s/2; then w = u - s_m, the chord's deviation from the mean
#: slope. In (w, s_m, s_d) the Hermite slope at any xi is a w + s_m + b s_d and l r'' is
#: c w + e s_d, with pure numbers a, b, c, e (l N3' + N2' + N4' = 1 and l N3'' + N2'' + N4'' = 0),
#: and the mirror image xi -> 1 - xi, which exchanges s_O and s_A, only flips the sign of s_d
#: (MIRROR_SIGN).
inv_l = sp.Symbol("inv_l", positive=True)  # 1/l, computed once per kernel
s_s = sp.Matrix(sp.symbols("ss_x ss_y", real=True))
s_d = sp.Matrix(sp.symbols("sd_x sd_y", real=True))
u = sp.Matrix(sp.symbols("u_x u_y", real=True))
s_m = sp.Matrix(sp.symbols("sm_x sm_y", real=True))
w = sp.Matrix(sp.symbols("w_x w_y", real=True))
COORDINATE_STEPS = [
    (list(d) + list(s_s) + list(s_d), list(d) + list(s_O + s_A) + list(s_O - s_A)),
    (list(u) + list(s_m) + list(s_d), list(inv_l * d) + list(s_s / 2) + list(s_d)),
    (list(w) + list(s_m) + list(s_d), list(u - s_m) + list(s_m) + list(s_d)),
]
MIRROR_SIGN = [1, 1, 1, 1, -1, -1]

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


def gauss_lobatto_unit(n):
    """n-point Gauss-Lobatto nodes and weights on [0, 1], the ends included, 20 digits."""
    x, w = gauss_lobatto(n, 20)
    return [(sp.Float((xk + 1) / 2, 20), sp.Float(wk / 2, 20)) for xk, wk in zip(x, w)]


def axial_and_bending_points(rule):
    """Quadrature of a Gauss formulation's rule "<kind>_<axial points>_<bending points>": the
    axial term by Gauss-Legendre ("gauss") or Gauss-Lobatto ("lobatto") points, the bending
    term by Gauss-Legendre points.

    Lobatto points on the axial term remove membrane locking (docs/kernels.md): two of the
    three sit on the nodes, which neighbouring elements share, so in the inextensible limit a
    mesh of n elements carries about 2n axial constraints instead of the 3n to 5n of Gauss
    points, and bending keeps its full order. Three points still see every axial strain a
    cubic element has (a quadratic in xi), so a free element has no spurious zero-energy mode."""
    kind, n_axial, n_bending = rule.split("_")
    axial = {"gauss": gauss_legendre_unit, "lobatto": gauss_lobatto_unit}[kind](int(n_axial))
    return axial, gauss_legendre_unit(int(n_bending))


def _integral_floats_exact(expr):
    """Quadrature coefficients as the doubles they become: whole numbers exact (1.0 * x -> x),
    the rest rounded to double, so equal coefficients are equal symbols for CSE."""
    return expr.xreplace({f: sp.Integer(int(f)) if f == int(f) else sp.Float(float(f), 17)
                          for f in expr.atoms(sp.Float)})


def _coefficient(v):
    """A coefficient of B~ (20 digits) as the double it becomes, with zeros and whole numbers
    exact: identities such as l N3' + N2' + N4' = 1 hold to 20 digits, not exactly."""
    v = sp.Float(v, 20)
    if abs(v) < 1e-15:
        return sp.Integer(0)
    return sp.Integer(int(float(v))) if float(v) == int(float(v)) else sp.Float(float(v), 17)


def _coordinate_steps():
    """COORDINATE_STEPS with the matrix R of each step (new = R old, in l), and
    (steps, rho_hat, R_total in 1/l, R_inv) with rho_hat = R_total rho, rho = R_inv rho_hat.
    R_inv turns a term's B into B~; R_total maps its residual rows and gradient back at once."""
    steps, previous = [], list(rho)
    for symbols, expressions in COORDINATE_STEPS:
        steps.append((symbols, expressions, sp.Matrix(
            [[sp.diff(v, r) for r in previous] for v in expressions]).xreplace({inv_l: 1 / l})))
        previous = symbols
    R_total = sp.eye(6)
    for _, _, R in steps:
        R_total = R * R_total
    return steps, sp.Matrix(previous), R_total.xreplace({l: 1 / inv_l}), R_total.inv()


class Term:
    """One piece of the strain energy, U_term = 1/2 (z - z0)^T W (z - z0), with

    p = B rho   the term's inputs, linear in rho (slope and r'' at a Gauss point, or rho),
    z = z(p)    its strain measures (nonlinear), z0 their reference values,
    W           a constant weight matrix (stiffness times quadrature weight times length).
    """

    def __init__(self, p_of_rho, strains, W, z0=None, rotation_invariant=False):
        self.inputs = [sp.expand(v) for v in p_of_rho]  # as given (quadrature to 20 digits)
        # strains(Q^T rho) = strains(rho) for every rotation Q of the plane (inputs rho only):
        # the derivation then works in the chord frame (Derivation._add_chord_frame_term).
        self.rotation_invariant = rotation_invariant
        self.p_of_rho = [_integral_floats_exact(v) for v in self.inputs]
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

    A term whose inputs are not rho itself (a Gauss point) is written in the coordinates
    rho_hat = (w, s_m, s_d) of COORDINATE_STEPS as p = Lambda p~, p~ = B~ rho_hat, with B~ pure
    numbers and Lambda a diagonal of powers of l (1/l for r''); its strains are differentiated
    with respect to p~. Gradient and Hessian are formed in rho_hat and mapped back to rho one
    coordinate step at a time (sums, differences, halves and 1/l).

    For the Hessian, each such term first gets its stresses sigma and (z - z0)^T sigma (the
    energy is half their sum), then its local force J^T sigma and local stiffness
    J^T W J + sum_k sigma_k Z_k as symbols (a stage each); terms whose inputs are among
    another's (the axial and bending points at the same xi) are added into it first. Two terms
    that are mirror images (xi -> 1 - xi: B~' = S B~ T, S a sign per input, T = diag(MIRROR_SIGN))
    are then summed and differenced, K + S K' S and K - S K' S (likewise the forces): the sum
    maps to the mirror-even blocks of the rho_hat Hessian, the difference to the odd-even ones,
    so a pair costs about what one point costs. The rho_hat gradient and Hessian, and each
    coordinate step back, are named too, so each output is a short combination.
    The emitter runs CSE on each stage, so the code keeps this structure instead of
    differentiating an expanded energy.

    The same stages give the energy as a sum of squares, U = 1/2 |r|^2 with the strain
    residuals r = L^T (z - z0) (W = L L^T) and dr/drho = L^T J B: the form in which a
    Gauss-Newton solver (Ceres) sees the material stiffness without squaring K.
    """

    def __init__(self, terms):
        self.coordinate_definitions = []  # (symbol, expression), if any term is mapped
        self.norm_definitions = []  # (symbol, expression in p), see _half_powers
        self._norms = {}
        self._ladder_bases = set()
        self.coordinate_comment = ("Coordinates of the Gauss terms: slope sum and difference, "
                                   "u = d/l, mean slope, w = u - s_m")
        self.p_definitions = []  # (symbol, expression in rho or rho_hat), shared between terms
        self.strain_definitions = {"energy": [], "gradient": [], "hessian": []}
        self.hessian_stages = []  # (comment, prefix, [(symbol, expression)]), Hessian only
        self.energy = sp.Integer(0)
        self.energy_local = sp.Integer(0)  # the same energy, through the named stresses
        self.grad = sp.zeros(6, 1)
        self.grad_local = sp.zeros(6, 1)  # the same gradient, through the local forces
        self.hess = sp.zeros(6, 6)
        self.strain_values = []  # every term's z, in term order: what the Strains kernel writes
        self.residuals = []      # strain residuals, in z symbols
        self.residual_rows = []  # their gradients with respect to rho (6 entries each)

        self._steps, self._rho_hat, self._R_total, self._R_inv = _coordinate_steps()
        self._seen, self._rows = {}, {}  # p symbol of each distinct input; its (B~ row, scale)
        self._stresses, self._twice_energy = [], []  # named for the Hessian kernel
        self._groups = []  # mapped terms: [t, inputs, force, stiffness], merged when shared
        self._grad_hat = sp.zeros(6, 1)  # through J, for the gradient and residual kernels
        for t, term in enumerate(terms):
            self._add_term(t, term)
        self._norms_everywhere()
        if not self._groups:
            return  # rho itself is every term's input: nothing to fold or map back
        self.energy_local += sp.Mul(sp.Float(0.5), sp.Add(*self._twice_energy), evaluate=False)
        local, named = self._name_local_quantities()
        pair, grad_hat, hess_hat = self._fold_mirror_pairs(named)
        self.hessian_stages = [
            ("Stresses sigma = W (z - z0)", "r", self._stresses),
            ("Local force J^T sigma and stiffness J^T W J + sigma Z of each term", "k", local),
            ("Sums and differences of mirror-image terms", "m", pair)]
        g, h = self._map_back(grad_hat, hess_hat)
        self.grad_local += g
        self.hess += h
        self.hessian_stages = [s for s in self.hessian_stages if s[2]]
        self.coordinate_definitions = [(inv_l, 1 / l)]
        for symbols, expressions, _ in self._steps:
            for symbol, v in zip(symbols, expressions):
                if symbol != v:
                    self.coordinate_definitions.append((symbol, _as_emitted(v)))
        self.grad += (self._R_total.T * self._grad_hat).applyfunc(_as_emitted)

    def _term_inputs(self, term):
        """(B, B~, scale, inputs, is_mapped) of a term: B = dp/drho; a Gauss term's inputs are
        rewritten as Lambda B~ rho_hat (numeric B~, so mirror pairs and shared points are
        recognised by comparing numbers), rho itself stays as it is."""
        B = sp.Matrix([[sp.diff(v, r) for r in rho] for v in term.p_of_rho])
        if B == sp.eye(len(rho)):
            return B, B, [1] * B.rows, term.p_of_rho, False
        B_hat, scale = _split_powers_of_l(
            sp.Matrix([[sp.diff(v, r) for r in rho] for v in term.inputs]) * self._R_inv)
        B_hat = B_hat.applyfunc(_coefficient)
        return B, B_hat, scale, list(B_hat * self._rho_hat), True

    def _input_symbols(self, B_hat, scale, inputs):
        """One p symbol per distinct input expression, shared between terms (the axial and
        bending points at the same xi read the same slope)."""
        p = []
        for i, v in enumerate(inputs):
            v = _integral_floats_exact(sp.expand(v))
            if v not in self._seen:
                self._seen[v] = sp.Symbol(f"p{len(self._seen)}", real=True)
                self.p_definitions.append((self._seen[v], v))
                self._rows[self._seen[v]] = (B_hat.row(i), scale[i])
            p.append(self._seen[v])
        return p

    def _add_term(self, t, term):
        """One term's contributions: energy and strain residuals; gradient and Hessian directly
        in rho for a term in rho, else its rho_hat gradient (for the gradient kernels) and its
        local force and stiffness in named stresses, into a group (mapped back later)."""
        if term.rotation_invariant:
            return self._add_chord_frame_term(t, term)
        B, B_hat, scale, inputs, is_mapped = self._term_inputs(term)
        p = self._input_symbols(B_hat, scale, inputs)
        z, J, Z_of = self._strain_quantities(t, term, p, scale)
        self.strain_values += list(z)
        n = len(z)
        sigma = term.W * (z - term.z0)
        root = term.W.cholesky(hermitian=False).T  # L^T
        r = root * (z - term.z0)
        dr = root * J * B_hat
        if is_mapped:
            dr = (dr * self._R_total).applyfunc(_as_emitted)
        for k in range(n):
            self.residuals.append(sp.expand(r[k]))
            self.residual_rows.append([dr[k, i] for i in range(6)])
        self.energy += ((z - term.z0).T * sigma)[0] / 2
        if is_mapped:  # stresses and twice the term's energy, named for the Hessian kernel
            sigma_named = sp.Matrix(n, 1, lambda k, _: _named(
                self._stresses, f"sigma{t}_{k}", sigma[k]))
            self._twice_energy.append(_named(
                self._stresses, f"U{t}", ((z - term.z0).T * sigma_named)[0]))
        else:
            self.energy_local += ((z - term.z0).T * sigma)[0] / 2
        if not is_mapped:
            force = J.T * sigma
            stiffness = J.T * term.W * J
            for k in range(n):
                stiffness += sigma[k] * Z_of[k]
            self.grad += B.T * force
            self.grad_local += B.T * force
            self.hess += B.T * stiffness * B
            return
        self._grad_hat += B_hat.T * (J.T * sigma)
        # The Hessian kernel reads the stresses by name: they enter every stiffness entry.
        force = J.T * sigma_named
        stiffness = J.T * term.W * J
        for k in range(n):
            stiffness += sigma_named[k] * Z_of[k]
        _add_to_groups(self._groups, t, p, force, stiffness)

    def _add_chord_frame_term(self, t, term):
        """A rotation-invariant term in rho, evaluated at rho' = Q^T rho, Q = diag(R, R, R) with
        R = [i j] the chord frame (i = d/|d|, j = k x i): there d' = (|d|, 0), so J and Z lose
        most of their entries (d'_y = 0 is substituted after differentiating). Invariance gives
        grad = Q grad', hess = Q hess' Q^T and dr/drho = dr/drho' Q^T."""
        assert [v for v in term.p_of_rho] == list(rho), "chord frame: inputs must be rho"
        _assert_rotation_invariant(term)
        chord, inv_chord = sp.symbols("chord inv_chord", positive=True)
        i = sp.Matrix(sp.symbols("i_x i_y", real=True))
        self.coordinate_comment = "Chord frame: |d|, i = d/|d|, j = (-i_y, i_x)"
        self.coordinate_definitions = [(chord, sp.sqrt(d[0]**2 + d[1]**2)),
                                       (inv_chord, 1 / chord),  # the only division by |d|
                                       (i[0], d[0] * inv_chord), (i[1], d[1] * inv_chord)]
        p = [sp.Symbol("p0", positive=True)] + list(sp.symbols("p1:6", real=True))
        for s, q in ((s_O, p[2:4]), (s_A, p[4:6])):  # components along i and j
            self.p_definitions += [(q[0], i[0] * s[0] + i[1] * s[1]),
                                   (q[1], i[0] * s[1] - i[1] * s[0])]
        self.p_definitions.insert(0, (p[0], chord))
        def frame(v):  # at d'_y = 0, with 1/|d| read from inv_chord
            return v.xreplace({p[1]: 0}).replace(
                lambda a: a.is_Pow and a.base == p[0] and a.exp.is_negative,
                lambda a: inv_chord**-a.exp)
        z, J, Z_of = self._strain_quantities(t, term, p, [1] * 6, frame)
        self.strain_values += list(z)
        n = len(z)
        R = sp.Matrix([[i[0], -i[1]], [i[1], i[0]]])
        Q = sp.diag(R, R, R)
        sigma = term.W * (z - term.z0)
        root = term.W.cholesky(hermitian=False).T  # L^T
        r = root * (z - term.z0)
        dr = root * J * Q.T
        for k in range(n):
            self.residuals.append(sp.expand(r[k]))
            self.residual_rows.append([dr[k, c] for c in range(6)])
        self.energy += ((z - term.z0).T * sigma)[0] / 2
        self.grad += Q * (J.T * sigma)
        # The Hessian kernel names the stresses (they enter the energy, force and stiffness)
        # and the chord-frame Hessian, which is then rotated.
        stresses = []
        sigma = sp.Matrix(n, 1, lambda k, _: _named(stresses, f"sigma{t}_{k}", sigma[k]))
        self.energy_local += ((z - term.z0).T * sigma)[0] / 2
        self.grad_local += Q * (J.T * sigma)
        stiffness = J.T * term.W * J
        for k in range(n):
            stiffness += sigma[k] * Z_of[k]
        local = []
        K = sp.Matrix(6, 6, lambda a, b: _named(
            local, f"H{t}_{min(a, b)}_{max(a, b)}", stiffness[min(a, b), max(a, b)],
            unique=(a <= b)))
        self.hessian_stages += [("Stresses sigma = W (z - z0)", "r", stresses),
                                ("Hessian in the chord frame", "k", local)]
        self.hess += Q * K * Q.T

    def _strain_quantities(self, t, term, p, scale, frame=None):
        """Stage 1 of one term: z, J = dz/dp and each Z_k = d2z_k/dp2 (upper triangle named),
        as symbols. The strains see p scaled by Lambda, so they differentiate in p~; frame, if
        given, rewrites each derivative for the point where it is evaluated."""
        z_expr = [sp.factor_terms(z) for z in term.strains([s * q for s, q in zip(scale, p)])]
        n, m = len(z_expr), len(p)
        for v in z_expr:  # bases whose second derivatives reach N^(-5/2): see _half_powers
            self._ladder_bases |= {a.base for a in sp.diff(v, p[0], p[0]).atoms(sp.Pow)
                                   if _is_half_power(a) and a.exp <= -sp.Rational(5, 2)}
        at = (lambda v: sp.factor_terms(frame(v))) if frame else (lambda v: v)
        z = sp.Matrix([self._strain("energy", f"z{t}_{k}", at(z_expr[k])) for k in range(n)])
        J = sp.Matrix(n, m, lambda k, i: self._strain(
            "gradient", f"J{t}_{k}_{i}", at(sp.diff(z_expr[k], p[i]))))
        Z_of = [sp.Matrix(m, m, lambda i, j: self._strain(
            "hessian", f"Z{t}_{k}_{min(i, j)}_{max(i, j)}",
            at(sp.diff(z_expr[k], p[min(i, j)], p[max(i, j)])), unique=(i <= j)))
            for k in range(n)]
        return z, J, Z_of

    def _name_local_quantities(self):
        """Each group's local force and stiffness (upper triangle) as symbols of one stage:
        (definitions, [(t, p, B~, f, K)])."""
        local, named = [], []
        for t, p, force, stiffness in self._groups:
            m = len(p)
            B_hat = sp.Matrix([self._rows[q][0] for q in p])
            f = sp.Matrix(m, 1, lambda i, _: _named(local, f"G{t}_{i}", force[i]))
            K = sp.Matrix(m, m, lambda i, j: _named(
                local, f"H{t}_{min(i, j)}_{max(i, j)}", stiffness[min(i, j), max(i, j)],
                unique=(i <= j)))
            named.append((t, p, B_hat, f, K))
        return local, named

    def _mirror_partner(self, named, a, paired):
        """Index of the first unpaired group after a that is a's mirror image (same powers of
        l per input, B~' = S B~ T), or None."""
        T = sp.diag(*MIRROR_SIGN)
        _, p, B_hat, _, _ = named[a]
        scales = [self._rows[q][1] for q in p]
        return next((b for b in range(a + 1, len(named)) if b not in paired
                     and [self._rows[q][1] for q in named[b][1]] == scales
                     and _mirror_signs(B_hat, named[b][2] * T) is not None), None)

    def _fold_mirror_pairs(self, named):
        """Gradient and Hessian in rho_hat from the named local quantities. A mirror pair is
        summed and differenced first: the sum only reaches the mirror-even blocks, the
        difference only the odd-even ones, so the pair costs about one point.
        Returns (pair definitions, gradient, Hessian)."""
        T = sp.diag(*MIRROR_SIGN)
        even = sp.diag(*[(1 + s) // 2 for s in MIRROR_SIGN])
        odd = sp.eye(6) - even
        pair, grad_hat, hess_hat = [], sp.zeros(6, 1), sp.zeros(6, 6)
        paired = set()
        for a, (t, p, B_hat, f, K) in enumerate(named):
            if a in paired:
                continue
            partner = self._mirror_partner(named, a, paired)
            if partner is None:
                grad_hat += B_hat.T * f
                hess_hat += B_hat.T * K * B_hat
                continue
            paired.update((a, partner))
            S = sp.diag(*_mirror_signs(B_hat, named[partner][2] * T))
            f2, K2 = S * named[partner][3], S * named[partner][4] * S
            m = len(p)
            f_even = sp.Matrix(m, 1, lambda i, _: _named(pair, f"Gs{t}_{i}", f[i] + f2[i]))
            f_odd = sp.Matrix(m, 1, lambda i, _: _named(pair, f"Gd{t}_{i}", f[i] - f2[i]))
            K_even = sp.Matrix(m, m, lambda i, j: _named(
                pair, f"Hs{t}_{min(i, j)}_{max(i, j)}",
                K[min(i, j), max(i, j)] + K2[min(i, j), max(i, j)], unique=(i <= j)))
            K_odd = sp.Matrix(m, m, lambda i, j: _named(
                pair, f"Hd{t}_{min(i, j)}_{max(i, j)}",
                K[min(i, j), max(i, j)] - K2[min(i, j), max(i, j)], unique=(i <= j)))
            grad_hat += even * B_hat.T * f_even + odd * B_hat.T * f_odd
            mapped_even, mapped_odd = B_hat.T * K_even * B_hat, B_hat.T * K_odd * B_hat
            hess_hat += (even * mapped_even * even + odd * mapped_even * odd
                         + even * mapped_odd * odd + odd * mapped_odd * even)
        return pair, grad_hat, hess_hat

    def _map_back(self, g, h):
        """Gradient and Hessian from rho_hat back to rho, one coordinate step at a time: each
        step's results are named (a Hessian stage each), so every entry is a short sum."""
        for k in reversed(range(len(self._steps))):
            symbols, _, R = self._steps[k]
            defs = []
            g = sp.Matrix(6, 1, lambda i, _: _named(defs, f"g{k}_{symbols[i]}", g[i]))
            h = sp.Matrix(6, 6, lambda i, j: _named(
                defs, f"h{k}_{symbols[min(i, j)]}_{symbols[max(i, j)]}", h[min(i, j), max(i, j)],
                unique=(i <= j)))
            names = ", ".join(str(v)[:-2] for v in symbols[::2])
            self.hessian_stages.append((f"Gradient and Hessian in ({names})", f"q{k}_", defs))
            R = R.xreplace({l: 1 / inv_l})
            g, h = (R.T * g).applyfunc(_as_emitted), (R.T * h * R).applyfunc(_as_emitted)
        return g, h

    def _strain(self, stage, name, expr, unique=True):
        """A symbol for a nonzero stage-1 quantity (0 stays 0), recorded once."""
        return _named(self.strain_definitions[stage], name, self._half_powers(expr), unique)

    def _half_powers(self, expr):
        """Half-integer powers of a sum of squares N (|r'|^2 at a point) through one square
        root and one division per N: N^(1/2+k) = N^k rn and N^(-1/2-k) = n nn^k, with N,
        rn = sqrt(N), nn = 1/N and n = rn nn named once (norm_definitions). Otherwise each
        power is its own sqrt and division, and N^(-5/2) a call of std::pow. Only for bases
        that reach N^(-5/2) (kappa = r' x r'' / |r'|^3): up to N^(-3/2) the printed
        sqrt and division cost the same (gerstmayr_irschik keeps its code)."""
        def rewrite(a):
            N, r, n, nn = self._norm(a.base)
            k = a.exp - sp.Rational(1, 2)
            return N**k * r if k >= 0 else n * nn**(-k - 1)
        return expr.replace(
            lambda a: _is_half_power(a) and a.base in self._ladder_bases, rewrite).xreplace({base: N for base, (N, _, _, _) in self._norms.items()})

    def _norm(self, base):
        """(N, r, n, nn) named for a base N, defined once."""
        if base not in self._norms:
            k = len(self._norms)
            N, r, n, nn = (sp.Symbol(f"{name}{k}", positive=True)
                           for name in ("N", "rn", "n", "nn"))
            self._norms[base] = (N, r, n, nn)
            # sqrt and division side by side, not one after the other
            self.norm_definitions += [(N, base), (r, sp.sqrt(N)), (nn, 1 / N), (n, r * nn)]
        return self._norms[base]

    def _norms_everywhere(self):
        """N in the stage-1 quantities formed before N was named (the axial point at xi = 1/2
        comes before the bending point that names its |r'|^2), and N^-k = nn^k: a product
        instead of a division, since n is formed anyway."""
        nn_of = {N: nn for N, _, _, nn in self._norms.values()}
        for definitions in self.strain_definitions.values():
            for k, (symbol, v) in enumerate(definitions):
                for base, (N, _, _, _) in self._norms.items():
                    v = v.subs(base, N)
                v = v.replace(lambda a: a.is_Pow and a.base in nn_of and a.exp.is_Integer
                              and a.exp < 0, lambda a: nn_of[a.base]**-a.exp)
                definitions[k] = (symbol, v)


def _is_half_power(a):
    return a.is_Pow and a.exp.is_Rational and a.exp.q == 2


def _assert_rotation_invariant(term):
    """strains(Q^T rho) = strains(rho) at a sample point and angle (the chord frame needs it)."""
    c, s = sp.cos(sp.Rational(7, 10)), sp.sin(sp.Rational(7, 10))
    point = [sp.Rational(v, 7) for v in (9, 2, 8, -3, 5, 4)]
    turned = []
    for x, y in zip(point[0::2], point[1::2]):
        turned += [c * x - s * y, s * x + c * y]
    values = {l: sp.Rational(3, 2)}
    for a, b in zip(term.strains(point), term.strains(turned)):
        assert abs(sp.N((a - b).subs(values), 30)) < 1e-25, "term is not rotation invariant"


def _named(definitions, name, expr, unique=True):
    """A symbol for a quantity, recorded once in definitions; numbers and symbols stay
    themselves (a J or Z entry of 1 must not become a multiplication)."""
    if expr.is_Number or expr.is_Symbol:
        return expr
    symbol = sp.Symbol(name, real=True)
    if unique:
        definitions.append((symbol, expr))
    return symbol


def _as_emitted(v):
    """An expression as the generated code computes it: fractions as doubles (0.5 x, not
    (1.0/2.0) x), and c (a + b) one product and one sum."""
    v = sp.sympify(v)
    fractions = {q: sp.Float(q, 17) for q in v.atoms(sp.Rational) if not q.is_Integer}
    if not fractions:
        return v
    if v.is_Mul:
        return sp.Mul(*[_as_emitted(a) for a in v.args], evaluate=False)
    if v.is_Add:
        return sp.Add(*[_as_emitted(a) for a in v.args], evaluate=False)
    return v.xreplace(fractions)


def _add_to_groups(groups, t, p, force, stiffness):
    """Adds a term's local force and stiffness into a group whose inputs contain its own, or
    the group into it if its inputs contain the group's; else starts a group.
    A group is [t, inputs, force, stiffness], named after its term with the most inputs."""
    for group in groups:
        if len(p) > len(group[1]):
            if set(group[1]) <= set(p):
                group[0], group[1], group[2], group[3], t, p, force, stiffness = (
                    t, p, force, stiffness, *group)
            else:
                continue
        if set(p) <= set(group[1]):
            at = [group[1].index(q) for q in p]
            for i, a in enumerate(at):
                group[2][a] += force[i]
                for j, b in enumerate(at):
                    group[3][a, b] += stiffness[i, j]
            return
    groups.append([t, p, force, stiffness])


def _split_powers_of_l(B):
    """B = Lambda B~ with B~ free of l and Lambda = diag(l^k): (B~, [l^k per row])."""
    B_num, scale = sp.zeros(*B.shape), []
    for i in range(B.rows):
        row = [sp.expand(v) for v in B.row(i)]
        powers = {sp.degree(sp.numer(sp.together(v)), l) - sp.degree(sp.denom(sp.together(v)), l)
                  for v in row if v != 0}
        assert len(powers) == 1, f"row {i} of B mixes powers of l: {row}"
        k = powers.pop()
        scale.append(l**k if k >= 0 else inv_l**-k)
        for j, v in enumerate(row):
            B_num[i, j] = sp.expand(v / l**k)
            assert not B_num[i, j].has(l), f"B entry {v} is not a power of l times a number"
    return B_num, scale


def _mirror_signs(B, B_mirrored):
    """Signs s with B_mirrored = diag(s) B, if any (rows of zeros excluded)."""
    signs = []
    for i in range(B.rows):
        if B.row(i) == B_mirrored.row(i) and any(v != 0 for v in B.row(i)):
            signs.append(1)
        elif B.row(i) == -B_mirrored.row(i) and any(v != 0 for v in B.row(i)):
            signs.append(-1)
        else:
            return None
    return signs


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
