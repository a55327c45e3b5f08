"""Berzeri-Shabana element (J. Sound Vib. 2000): Green axial strain, exact curvature.

    eps = (r'.r' - 1) / 2,   kappa = (r' x r'')_z / |r'|^3,
    U = 1/2 int ( EA eps^2 + EI kappa^2 ) dx

by quadrature, each rule its own kernel (lobatto_3_3 is free of membrane locking:
element_algebra.axial_and_bending_points).
"""

import sympy as sp

from element_algebra import Term, axial_and_bending_points, curvature_vector, l, slope

NAME = "berzeri_shabana"
TITLE = "Berzeri-Shabana: Green strain, kappa = r' x r'' / |r'|^3"
RULES = {"gauss_5_3": "5 Gauss points axial, 3 bending",
         "lobatto_3_3": "3 Lobatto points axial (xi = 0, 1/2, 1; locking-free), 3 Gauss bending"}
USES_REFERENCE_STRAIN = False


def terms(rule, EA, EI, eps0, kappa0):
    del eps0, kappa0  # straight, unstrained reference only
    axial, bending = axial_and_bending_points(rule)
    out = []
    for x_g, w_g in axial:
        out.append(Term(list(slope(x_g)), lambda p: [(p[0]**2 + p[1]**2 - 1) / 2],
                        [[EA * l * w_g]]))
    for x_g, w_g in bending:
        cross = lambda p: p[0] * p[3] - p[1] * p[2]  # noqa: E731
        out.append(Term(list(slope(x_g)) + list(curvature_vector(x_g)),
                        lambda p: [cross(p) / (p[0]**2 + p[1]**2)**sp.Rational(3, 2)],
                        [[EI * l * w_g]]))
    return out
