"""Gerstmayr-Irschik element (J. Sound Vib. 2008): axial strain |r'| - 1, material curvature.

    eps = |r'| - 1,   K = (r'_x r''_y - r'_y r''_x) / |r'|^2,
    U = 1/2 int ( EA (eps - eps0)^2 + EI (K - kappa0)^2 ) dx

by Gauss-Legendre quadrature: the rule is part of the formulation, so each rule is its own
kernel. eps0 and kappa0 are the element's constant reference strain and curvature (a
straight or circular-arc reference).
"""

import sympy as sp

from element_algebra import Term, curvature_vector, gauss_legendre_unit, l, slope

NAME = "gerstmayr_irschik"
TITLE = "Gerstmayr-Irschik: eps = |r'| - 1, K = r' x r'' / |r'|^2"
RULES = {"gauss_5_3": (5, 3), "gauss_4_2": (4, 2)}
USES_REFERENCE_STRAIN = True


def terms(rule, EA, EI, eps0, kappa0):
    n_axial, n_bending = RULES[rule]
    out = []
    for x_g, w_g in gauss_legendre_unit(n_axial):
        out.append(Term(list(slope(x_g)), lambda p: [sp.sqrt(p[0]**2 + p[1]**2) - 1],
                        [[EA * l * w_g]], [eps0]))
    for x_g, w_g in gauss_legendre_unit(n_bending):
        out.append(Term(list(slope(x_g)) + list(curvature_vector(x_g)),
                        lambda p: [(p[0] * p[3] - p[1] * p[2]) / (p[0]**2 + p[1]**2)],
                        [[EI * l * w_g]], [kappa0]))
    return out
