"""Gerstmayr-Irschik element (J. Sound Vib. 2008): axial strain |r'| - 1, material curvature.

    eps = |r'| - 1,   K = (r'_x r''_y - r'_y r''_x) / |r'|^2,
    U = 1/2 int ( EA (eps - eps0)^2 + EI (K - kappa0)^2 ) dx

by quadrature: the rule is part of the formulation, so each rule is its own kernel
(lobatto_3_3 is free of membrane locking: element_algebra.axial_and_bending_points). eps0 and kappa0 are the element's constant reference strain and curvature (a
straight or circular-arc reference).
"""

import sympy as sp

from element_algebra import Term, axial_and_bending_points, curvature_vector, l, slope

NAME = "gerstmayr_irschik"
TITLE = "Gerstmayr-Irschik: eps = |r'| - 1, K = r' x r'' / |r'|^2"
RULES = {"gauss_5_3": "5 Gauss points axial, 3 bending", "gauss_4_2": "4 and 2 Gauss points",
         "lobatto_3_3": "3 Lobatto points axial (xi = 0, 1/2, 1; locking-free), 3 Gauss bending"}
USES_REFERENCE_STRAIN = True


def terms(rule, EA, EI, eps0, kappa0):
    axial, bending = axial_and_bending_points(rule)
    out = []
    for x_g, w_g in axial:
        out.append(Term(list(slope(x_g)), lambda p: [sp.sqrt(p[0]**2 + p[1]**2) - 1],
                        [[EA * l * w_g]], [eps0]))
    for x_g, w_g in bending:
        out.append(Term(list(slope(x_g)) + list(curvature_vector(x_g)),
                        lambda p: [(p[0] * p[3] - p[1] * p[2]) / (p[0]**2 + p[1]**2)],
                        [[EI * l * w_g]], [kappa0]))
    return out
