#include "solvers/critical_points.h"

#include <cmath>

#include "common/check.h"

namespace ancf {
namespace {

// The mode of a limit point does work against the load; a bifurcation mode is orthogonal to
// it (exactly, by symmetry, in the classic cases: measured ~1e-15 there).
constexpr double kLimitAlignment = 1e-6;
constexpr int kMaxTrials = 80;

struct Trial {
  PathVector z;
  int negative_pivots = 0;
  double mu = 0;  // the eigenvalue nearest zero, signed by the side of the root: + on a's side
  Eigen::VectorXd phi;
};

}  // namespace

std::optional<CriticalPoint> LocateCriticalPoint(PathCorrector* corrector, const PathPoint& a, const PathPoint& b,
                                                 bool on_plane, int after) {
  ANCF_CHECK(corrector->symmetric() && a.negative_pivots >= 0 && b.negative_pivots >= 0 &&
             a.negative_pivots != b.negative_pivots);
  const PathVector za{a.q, a.load_factor}, chord{b.q - a.q, b.load_factor - a.load_factor};
  const auto evaluate = [&](const PathVector& z, Trial* trial) {
    if (!corrector->FactorizeAt(z)) return false;
    trial->z = z;
    trial->negative_pivots = corrector->NegativePivots();
    trial->mu = std::abs(corrector->NearestZeroEigenvalue(&trial->phi));
    if (trial->negative_pivots != a.negative_pivots) trial->mu = -trial->mu;
    return true;
  };
  const auto solve_at = [&](double t, Trial* trial) {
    PathCorrector::Constraint constraint;
    constraint.kind =
        on_plane ? PathCorrector::Constraint::Kind::kFixedPlane : PathCorrector::Constraint::Kind::kLoadFactor;
    constraint.point = {za.q + t * chord.q, za.lambda + t * chord.lambda};
    constraint.normal = chord;
    PathVector z = constraint.point;
    return corrector->Correct(constraint, &z, /*near_critical=*/true).status == SolveStatus::kConverged &&
           evaluate(z, trial);
  };
  Trial lo, hi, best;
  if (!evaluate(za, &lo) || !evaluate({b.q, b.load_factor}, &hi)) return std::nullopt;
  double t_lo = 0, t_hi = 1;
  lo.mu = std::abs(lo.mu);
  hi.mu = -std::abs(hi.mu);
  best = std::abs(lo.mu) < std::abs(hi.mu) ? lo : hi;
  const double mu_scale = std::max(std::abs(lo.mu), std::abs(hi.mu));
  int kept = 0;  // the end kept by the last two trials (Illinois halves its value)
  for (int k = 0; k < kMaxTrials && t_hi - t_lo > 1e-13; ++k) {
    double t = (t_lo * hi.mu - t_hi * lo.mu) / (hi.mu - lo.mu);
    if (!(t > t_lo && t < t_hi)) t = 0.5 * (t_lo + t_hi);
    Trial trial;
    if (!solve_at(t, &trial)) {
      t = 0.5 * (t_lo + t_hi);  // a trial that fails next to the root: bisect instead
      if (!solve_at(t, &trial)) return std::nullopt;
    }
    if (std::abs(trial.mu) < std::abs(best.mu)) best = trial;
    if (std::abs(trial.mu) <= 1e-15 * mu_scale) break;
    if (trial.mu > 0) {
      t_lo = t;
      lo = trial;
      if (kept == 1) hi.mu /= 2;
      kept = 1;
    } else {
      t_hi = t;
      hi = trial;
      if (kept == -1) lo.mu /= 2;
      kept = -1;
    }
  }
  CriticalPoint point;
  point.load_factor = best.z.lambda;
  point.after = after;
  point.negative_pivots_before = a.negative_pivots;
  point.negative_pivots_after = b.negative_pivots;
  point.q = best.z.q;
  point.mode = best.phi;
  corrector->FactorizeAt(best.z);  // the load pattern there, for the alignment
  point.load_alignment = corrector->LoadAlignment(best.phi);
  point.kind = point.load_alignment > kLimitAlignment ? CriticalPoint::Kind::kLimit : CriticalPoint::Kind::kBifurcation;
  return point;
}

}  // namespace ancf
