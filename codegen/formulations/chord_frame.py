"""The seed paper's chord-frame linear beam theory (Eq. 9-12), integrated exactly.

With i = d/|d| and j = k x i, Eq. 11-12 give the strains r'(x).i - 1 and r''(x).j. Writing
r' = N3' d + N2' s_O + N4' s_A (exact, since N1 + N3 = 1) and using d.j = 0:

    r'.i - 1 = N3'(x) lambda + N2'(x) alpha_O + N4'(x) alpha_A,
    r''.j    = N2''(x) beta_O + N4''(x) beta_A,

with the chord stretch lambda = |d| - l, the slopes' axial excess alpha = s.i - 1 and their
transverse components beta = s.j (N3' l + N2' + N4' = 1 absorbs the "-1" exactly). The
energy is then two constant quadratic forms in (lambda/l, alpha_O, alpha_A) and
(beta_O, beta_A): no quadrature, and the strain quantities are formed before any squaring,
so a rigid placement gives zero to round-off instead of a difference of O(l) numbers.

The strains do not change when rho is rotated (rotation_invariant), so the derivation
evaluates them in the chord frame itself, where d = (|d|, 0) and the slopes' components are
(alpha + 1, beta): there J and Z are nearly empty, and gradient and Hessian are rotated back.
"""

import sympy as sp

from element_algebra import N2, N3, N4, Term, d_dx, l, rho, xi

NAME = "chord_frame"
TITLE = "Chord-frame linear beam theory (seed paper, Eq. 9-12)"
RULES = {"exact": "closed-form integration of Eq. 12"}
USES_REFERENCE_STRAIN = False


def _axial_form():
    h = sp.Matrix([l * d_dx(N3), d_dx(N2), d_dx(N4)])  # multiplies (lambda/l, alpha_O, alpha_A)
    return (h * h.T).applyfunc(lambda f: sp.integrate(sp.expand(f), (xi, 0, 1)))


def _bending_form():
    h = sp.Matrix([d_dx(N2, 2), d_dx(N4, 2)])
    return (h * h.T).applyfunc(lambda f: l * sp.integrate(sp.expand(f), (xi, 0, 1)))


def terms(rule, EA, EI, eps0, kappa0):
    del rule, eps0, kappa0  # one exact rule; straight reference only

    def strains(p):
        dx, dy, sOx, sOy, sAx, sAy = p
        L = sp.sqrt(dx**2 + dy**2)
        return [L / l - 1,                       # lambda / l
                (sOx * dx + sOy * dy) / L - 1,   # alpha_O
                (sAx * dx + sAy * dy) / L - 1,   # alpha_A
                (dx * sOy - dy * sOx) / L,       # beta_O
                (dx * sAy - dy * sAx) / L]       # beta_A

    W = sp.diag(EA * l * _axial_form(), EI * _bending_form())
    return [Term(list(rho), strains, W, rotation_invariant=True)]
