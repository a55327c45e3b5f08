#pragma once

// Time integration of the equations of motion of a Model,
//     M q'' + F(q, q', t) + G(q)^T lambda = 0,    g(q, t) = 0,
// from (q0, v0) at t = 0. Five integrators (DynamicOptions::Integrator; docs/dynamics.md):
//
// generalized_alpha (Chung & Hulbert 1993, in the form of Arnold & Bruls 2007 for index-3
// constrained systems):
//   q_{n+1} = q_n + h v_n + h^2 (1/2 - beta) a_n + h^2 beta a_{n+1}
//   v_{n+1} = v_n + h (1 - gamma) a_n + h gamma a_{n+1}
//   (1 - alpha_m) a_{n+1} + alpha_m a_n = (1 - alpha_f) q''_{n+1} + alpha_f q''_n
// with the equations of motion and g = 0 enforced at t_{n+1}; alpha_m = (2 rho - 1)/(rho + 1),
// alpha_f = rho/(rho + 1), gamma = 1/2 + alpha_f - alpha_m, beta = (gamma + 1/2)^2 / 4 from the
// spectral radius at infinity rho (1: no numerical dissipation; 0: annihilates the highest
// frequencies in one step). Second order for every rho.
//
// midpoint: the implicit midpoint rule, q_{n+1} = q_n + h v_{n+1/2}, M (v_{n+1} - v_n) / h +
// F(q_{n+1/2}, v_{n+1/2}, t_{n+1/2}) = 0. Symplectic, second order, and it conserves every
// quadratic first integral exactly: the linear and angular momentum of a free body. No
// multiplier constraints.
//
// energy_momentum: the midpoint step with the internal force replaced by a discrete gradient
// of the strain energy between q_n and q_{n+1} (Gonzalez 1996, per element, projected so it
// keeps the rigid motions' symmetry): the energy is conserved to the Newton tolerance and the
// linear and angular momentum of a free system exactly, for any step; numerical_dissipation
// adds a strain-rate damping xi h. No multiplier constraints.
//
// The implicit schemes solve each step by Newton on the exact tangent (the damping's
// dependence on q and the discrete gradient's correction aside), scaled so the iteration
// matrix M + s K + s_C C stays well conditioned as h -> 0, with the multipliers in a
// saddle-point system when there are multiplier constraints. Under error control (the
// default; step_control) each step is checked by a local error estimate of the positions
// and by an energy guard before it is accepted, and the next step follows the estimate; at
// fixed steps a step whose Newton iteration fails is halved (down to min_time_step), and the
// step grows back after easy steps.
//
// rk4 (fixed step) and dopri5 (Dormand-Prince 5(4), adaptive, error per component against
// relative_tolerance |y| + absolute_tolerance scale): explicit, M factorized once, forces only
// (never a stiffness kernel). They need every constraint eliminated, and they estimate the
// highest frequency omega_max of the model before starting (power iteration on M^-1 K with K
// applied as a difference of forces): rk4 refuses a step beyond its stability limit
// 2.8 / omega_max, and both refuse a run that would need more than max_steps steps.
//
// Every run stops with a message, keeping what it computed (observe has seen every accepted
// step), when a residual or step is not finite, Newton fails at the smallest step, a
// constraint drifts after a converged step, or max_steps is reached.

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <ancf/model/model.h>
#include <ancf/solvers/solve_status.h>

namespace ancf {

// Optional damping, off unless set. Strain rate: Kelvin-Voigt, each strain residual of the
// element kernels gets a viscous stress strain_rate * (its elastic stress rate), so a
// rigid motion is not damped and the damping force is strain_rate * J^T J e'. Mass
// proportional: a force -mass_proportional * M v (also damps rigid motion: Rayleigh's alpha).
struct DampingOptions {
  double strain_rate = 0;        // [s]
  double mass_proportional = 0;  // [1/s]
  bool active() const { return strain_rate > 0 || mass_proportional > 0; }
};

// Time integration. Defaults give converged digits on smooth motions: the Newton step test
// 1e-10 sits far below the integrators' own error (docs/dynamics.md); the step size is the
// accuracy setting.
//   generalized_alpha: implicit, index-3 constraints with multipliers (docs/dynamics.md).
//   midpoint: implicit midpoint rule; conserves linear and angular momentum exactly.
//   rk4: explicit fixed-step; dopri5: explicit adaptive Dormand-Prince 5(4). The explicit
//   schemes need every constraint eliminated (no multiplier joints or drives), and refuse a
//   model whose stiffness would make the step absurd.
struct DynamicOptions {
  enum class Integrator { kGeneralizedAlpha, kMidpoint, kRk4, kDopri5, kEnergyMomentum };
  Integrator integrator = Integrator::kGeneralizedAlpha;
  // kAutomatic: error control for every integrator but rk4 (fixed). kError, kFixed: as named;
  // dopri5 is always error-controlled and rk4 always fixed (Validate refuses the other).
  enum class StepControl { kAutomatic, kError, kFixed };
  StepControl step_control = StepControl::kAutomatic;
  // 1e-7: D1's energy balance holds to ~1e-4 over 100 s with generalized-alpha at rho = 1
  // and the midpoint rule (docs/dynamics.md, "Long runs"); 1e-6 let it drift by 1.6e-3.
  double relative_tolerance = 1e-7;  // error control: local error per step, per component
  double absolute_tolerance = 1e-9;  // relative to the structure's length (positions)
  long max_steps = 10000000;         // a run that would need more steps is refused or stopped
  DampingOptions damping;
  double end_time = 1.0;
  // h: with error control the first step; fixed, the step, cut by halves when Newton fails
  // and regrown after easy steps.
  double time_step = 1e-3;
  double min_time_step = 1e-9;  // below this a failed step stops the run
  double max_time_step = 0;     // error control: the largest step; 0: no limit
  double rho_infinity = 1.0;    // spectral radius at infinity in [0, 1]; 1: no numerical dissipation
  // energy_momentum: algorithmic strain-rate damping of xi h, so a mode of frequency omega
  // loses energy at the damping ratio xi omega h / 2 (high frequencies only; first order in h
  // when on); 0: the energy is conserved.
  double numerical_dissipation = 0;
  int max_iterations = 20;   // Newton iterations per step
  double tolerance = 1e-10;  // scaled Newton step, as in the static solver
  // Implicit schemes: keep a factorized iteration matrix across iterations and steps while
  // it converges fast (solvers/implicit_integrators.cc); false: a fresh one every step.
  bool modified_newton = true;
  // Time between samples of the energy balance (what observers see in DynamicState::energy,
  // and the divergence guard's checks); 0: every step.
  double output_interval = 0;

  // Throws InputError("<path>.<field>", ...) naming the first field that breaks its rule:
  // ranges, and runs max_steps would stop or whose samples exceed 1e6 rows
  // (docs/scene-format.md, "Ranges").
  void Validate(const std::string& path = "dynamic_options") const;
  // Whether the step follows a local error estimate: step_control resolved for the integrator.
  bool error_controlled() const;
};

// The integrators by name, in Integrator order: "generalized_alpha", "midpoint", "rk4",
// "dopri5", "energy_momentum" (the names scene files and result files use).
inline constexpr const char* kIntegratorNames[] = {"generalized_alpha", "midpoint", "rk4", "dopri5", "energy_momentum"};
inline const char* IntegratorName(DynamicOptions::Integrator integrator) {
  return kIntegratorNames[static_cast<int>(integrator)];
}

// The step controls by name, in StepControl order: "automatic", "error", "fixed".
inline constexpr const char* kStepControlNames[] = {"automatic", "error", "fixed"};
inline const char* StepControlName(DynamicOptions::StepControl control) {
  return kStepControlNames[static_cast<int>(control)];
}

// Initial velocity field, a rigid motion: v(x) = velocity + angular_velocity k x (x - center),
// slopes turning at angular_velocity. Zero by default.
struct InitialMotion {
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
  double angular_velocity = 0;
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
};

// The energy balance at a sample: kinetic + strain - work of the loads + dissipated - work
// of the drives = total, constant up to the integrator's error; the momentum (beams:
// integral of rhoA r x r'; bodies: m X x X' + J angle', about the origin); and, with
// multiplier constraints, the largest violation |g|.
struct EnergySample {
  double kinetic = 0, strain = 0, potential = 0, dissipated = 0, drive_work = 0, total = 0;
  Eigen::Vector3d momentum = Eigen::Vector3d::Zero();  // (p_x, p_y, L_z)
  double constraint_violation = 0;
};

struct DynamicState {
  double t = 0;
  Eigen::VectorXd q, v, qdd;  // positions, velocities, accelerations
  Eigen::VectorXd a;          // generalized-alpha's acceleration-like variable
  Eigen::VectorXd lambda;     // multipliers (MultiplierNames order); empty without constraints
  // True at the samples of DynamicOptions::output_interval (always the first state and the
  // one at end_time): then `energy` holds this state's balance.
  bool sampled = false;
  EnergySample energy;
};

struct DynamicSummary {
  SolveStatus status = SolveStatus::kNotConverged;
  std::string message;
  // e.g. an explicit scheme's step held down by stiffness; the first sampled state with a
  // strain outside the elements' range (model/beam_sampling.h, kStrainBand), its time, beam,
  // element and value
  std::string warning;
  int steps = 0, rejected_steps = 0, iterations = 0;
  // Of the rejected steps, those whose energy rose more than the step's work explains (the
  // implicit schemes' guard: docs/dynamics.md).
  int energy_rejected_steps = 0;
  bool error_controlled = false;               // the step followed the local error estimate
  double smallest_step = 0, largest_step = 0;  // of the accepted steps
  int factorizations = 0;                      // implicit schemes: iteration matrices formed and factorized
  long force_evaluations = 0;                  // explicit schemes
  double omega_max = 0;                        // explicit schemes: the estimated highest frequency [rad/s]
  double time_reached = 0;
  double wall_time_seconds = 0;  // the run, the system's setup (pattern, mass matrix) included
  // Over the samples: max |total - total(0)| relative to the largest kinetic energy (or to
  // |total(0)|), and the largest change of |linear momentum| and of angular momentum.
  double energy_drift = 0, linear_momentum_drift = 0, angular_momentum_drift = 0;
  bool usable() const { return status == SolveStatus::kConverged; }
};

using DynamicObserver = std::function<void(const DynamicState&)>;

// The dofs' velocities of a rigid initial motion.
Eigen::VectorXd InitialVelocities(const Model& model, const InitialMotion& initial);

// Integrates the model from its reference with the initial motion's velocities (made
// consistent with the constraints; the initial accelerations solve the equations of motion).
// `observe` sees the initial state and every accepted step. The run stops, keeping what it
// computed, when its energy balance is lost (error above half the energy in play at a
// sample: it diverged, or its step is far too large). @throws InputError for invalid
// options, and when the model cannot be integrated by the chosen scheme (multiplier
// constraints for midpoint or an explicit scheme, an absurd explicit step, a beam without
// mass, follower loads, an inconsistent start), naming the field.
DynamicSummary Integrate(const Model& model, const DynamicOptions& options, const InitialMotion& initial = {},
                         const DynamicObserver& observe = nullptr);

// Why the model does not conserve linear (`angular` false) or angular momentum about the
// origin, so that its drift says nothing of the integrator: "supports (supports[0]), gravity
// (loads[1])"; empty when it is conserved. Linear momentum needs a free system: no supports,
// joints to the ground, drives, loads other than moments, or mass-proportional damping;
// angular momentum also no moments (strain-rate damping conserves both).
std::string MomentumNotConserved(const Model& model, const DynamicOptions& options, bool angular);

// The names of the multipliers, one per constraint row: "<item path>_<row within the item>"
// ("joints[2]_0", "drives[0]_0").
std::vector<std::string> MultiplierNames(const Model& model);

}  // namespace ancf
