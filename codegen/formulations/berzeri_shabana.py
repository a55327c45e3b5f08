"""Berzeri-Shabana element (J. Sound Vib. 2000): Green axial strain, exact curvature.

    eps = (r'.r' - 1) / 2,   kappa = (r' x r'')_z / |r'|^3,
    U = 1/2 int ( EA eps^2 + EI kappa^2 ) dx      by Gauss-Legendre quadrature, 5 / 3 points.
"""

import sympy as sp

from element_algebra import Term, curvature_vector, gauss_legendre_unit, l, slope

NAME = "berzeri_shabana"
TITLE = "Berzeri-Shabana: Green strain, kappa = r' x r'' / |r'|^3"
RULES = {"gauss_5_3": (5, 3)}
USES_REFERENCE_STRAIN = False


def terms(rule, EA, EI, eps0, kappa0):
    del eps0, kappa0  # straight, unstrained reference only
    n_axial, n_bending = RULES[rule]
    out = []
    for x_g, w_g in gauss_legendre_unit(n_axial):
        out.append(Term(list(slope(x_g)), lambda p: [(p[0]**2 + p[1]**2 - 1) / 2],
                        [[EA * l * w_g]]))
    for x_g, w_g in gauss_legendre_unit(n_bending):
        cross = lambda p: p[0] * p[3] - p[1] * p[2]  # noqa: E731
        out.append(Term(list(slope(x_g)) + list(curvature_vector(x_g)),
                        lambda p: [cross(p) / (p[0]**2 + p[1]**2)**sp.Rational(3, 2)],
                        [[EI * l * w_g]]))
    return out
