#pragma once

// The projected Gonzalez discrete gradient of one element's strain energy (Gonzalez, "Time
// integration and discrete Hamiltonian systems", J. Nonlinear Sci. 6 (1996) 449-467;
// docs/dynamics.md, "Discrete gradient (energy-momentum)"): between x0 and x1, with
// Delta = x1 - x0, m = (x0 + x1) / 2 and g = P dU/dx(m~) at the turned midpoint m~,
//
//     gradU = g + N d / (d . Delta),    N = U(x1) - U(x0) - g . Delta,    d = P Delta,
//
// P the orthogonal projector onto the complement of the element's rigid motions at m (the
// translations and the rotation generator A m). Then gradU . Delta = U(x1) - U(x0), and
// gradU is orthogonal to the rigid motions at m. d . Delta = |d|^2 in exact arithmetic; as
// the denominator it keeps the energy identity whatever round-off d carries.

#include <ancf/element/beam_element.h>

namespace ancf {

// How many times its estimated rounding error N must be, and |d| must be eps |Delta|, for
// the correction to be applied: the rounding measured in N stays below 2 times the estimate
// and in d below eps |Delta| (docs/dynamics.md), so an applied correction is within about
// 1/8 of its exact value at worst, and one left out changes the energy by at most 16 times
// the estimate.
inline constexpr double kNoiseFactor = 16;

// The state halfway through the rigid part of the step x0 -> x1: each end turned by half the
// chord's turn towards the other about its centre, averaged, at the mean centre. A rigid
// motion's own midpoint when x1 is a rigid image of x0 (m = (x0 + x1) / 2 is then shrunk by
// cos(theta / 2)); m + O(|Delta|^2) otherwise.
Vector8 TurnedMidpoint(const Vector8& x0, const Vector8& x1);

// v less its components along the element's rigid motions at m (translations, A m).
Vector8 RigidComplement(const Vector8& m, Vector8 v);

// The discrete gradient of `element`'s energy between x0 and x1 into `gradient` and, unless
// null, the Hessian at the turned midpoint into `hessian`. The correction is left out when it is
// round-off: |N| <= kNoiseFactor S, S the rounding error of N,
//     S = eps (|U0| + |U1| + |g| (|Delta| + |rho(m)|) + sqrt(2 (|U0| + |U1|) k)),
// or |d| <= kNoiseFactor eps |Delta| (then d's direction is round-off). rho is the chord and
// the slopes, what the kernels compute from, and k = EA l + 36 EI / l the stiffness the
// strains' rounding is weighted with (NoiseOfN). One energy kernel at each end, one gradient
// (or Hessian) kernel at the midpoint. @pre gradient != nullptr.
void ElementDiscreteGradient(const BeamElement& element, const Vector8& x0, const Vector8& x1, Vector8* gradient,
                             Matrix8* hessian);

// ElementDiscreteGradient's work after its kernels, for a caller that ran them in batches:
// `gradient` holds dU/dx at TurnedMidpoint(x0, x1) and becomes the discrete gradient;
// U0 = U(x0), U1 = U(x1). @pre gradient != nullptr.
void CorrectDiscreteGradient(const BeamElement& element, const Vector8& x0, const Vector8& x1, double U0, double U1,
                             Vector8* gradient);

}  // namespace ancf
