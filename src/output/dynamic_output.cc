#include "output/dynamic_output.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <sys/stat.h>

#include <nlohmann/json.hpp>

#include "common/input_error.h"
#include "common/planar.h"
#include "output/static_output.h"

namespace ancf {
namespace {

constexpr const char* kIntegratorNames[] = {"generalized_alpha", "midpoint", "rk4", "dopri5"};
constexpr int kVtkSamples = 4;  // points per element along the cubic shape functions
constexpr int kTotalColumn = 6;  // "total" in the fixed leading columns below

std::string NodeLabel(const Scene& scene, const NodeRef& node) {
  return scene.beams[node.beam].name + "_" + std::to_string(node.node);
}

}  // namespace

DynamicRecorder::DynamicRecorder(const DynamicSystem& system, const std::string& directory)
    : system_(system), model_(system.model()), directory_(directory),
      interval_(model_.scene().dynamic.output_interval) {
  const Scene& scene = model_.scene();
  columns_ = {"t", "kinetic", "strain", "potential", "dissipated", "drive_work", "total",
              "momentum_x", "momentum_y", "angular_momentum"};
  ANCF_CHECK(columns_[kTotalColumn] == "total");
  const ConstraintSet& constraints = system_.constraints();
  if (!constraints.empty()) {
    columns_.push_back("constraint_violation");
    for (int k = 0; k < constraints.num_rows(); ++k) {
      const std::string& path = constraints.RowPath(k);
      const int first = [&] { int j = k; while (j > 0 && constraints.RowPath(j - 1) == path) --j; return j; }();
      columns_.push_back("lambda_" + path + "_" + std::to_string(k - first));
    }
  }
  for (const NodeRef& node : scene.output.nodes) {
    columns_.push_back(NodeLabel(scene, node) + "_ux");
    columns_.push_back(NodeLabel(scene, node) + "_uy");
  }
  for (int b : scene.output.bodies) {
    for (const char* c : {"_x", "_y", "_angle"}) columns_.push_back(scene.bodies[b].name + c);
  }
  for (const RelativeOutput& r : scene.output.relative) {
    const std::string label = NodeLabel(scene, r.node) + "_in_" + scene.bodies[r.body].name;
    columns_.push_back(label + "_ux");
    columns_.push_back(label + "_uy");
  }
  // The balance error is judged against at least a thousandth of the energy the whole mass
  // has moving its size in the run's duration, so round-off in the first, nearly
  // motionless steps is not taken for divergence.
  double mass = 0;
  for (const BeamSpec& beam : scene.beams) mass += beam.section.rhoA * beam.length;
  for (const BodySpec& body : scene.bodies) mass += body.mass;
  const double speed = model_.length_scale() / scene.dynamic.end_time;
  energy_in_play_ = 1e-3 * mass * speed * speed;
  if (directory_.empty()) return;
  csv_.open(directory_ + "/time_series.csv", std::ios::trunc);
  if (!csv_) throw std::runtime_error("cannot write " + directory_ + "/time_series.csv");
  csv_ << std::setprecision(17);
  for (size_t k = 0; k < columns_.size(); ++k) csv_ << (k ? "," : "") << columns_[k];
  csv_ << "\n" << std::flush;
  if (scene.output.vtk && ::mkdir((directory_ + "/vtk").c_str(), 0755) != 0 && errno != EEXIST) {
    throw std::runtime_error("cannot create " + directory_ + "/vtk");
  }
}

int DynamicRecorder::Column(const std::string& name) const {
  const auto found = std::find(columns_.begin(), columns_.end(), name);
  return found == columns_.end() ? -1 : static_cast<int>(found - columns_.begin());
}

void DynamicRecorder::Observe(const DynamicState& s) {
  const Eigen::VectorXd x = model_.Expand(s.q, 1.0);
  const ConstraintSet& constraints = system_.constraints();
  if (x_previous_.size() > 0) {
    // Work, dissipation and drive work over the step, by the trapezoidal rule where they
    // are rates (exact for the loads' work when their factors are constant).
    const double h = s.t - previous_.t;
    const std::vector<double> factors = system_.LoadFactors(0.5 * (s.t + previous_.t));
    work_ += system_.statics().LoadWork(x_previous_, x, factors.empty() ? nullptr : &factors);
    if (system_.damped()) {
      dissipated_ += 0.5 * h * (system_.DampingPower(previous_.q, previous_.v) + system_.DampingPower(s.q, s.v));
    }
    if (!constraints.empty() && s.lambda.size() > 0) {
      // The constraint forces -G^T lambda do work only through moving constraints: power
      // -v^T G^T lambda = lambda^T g_t.
      drive_work_ += 0.5 * h * (previous_.lambda.dot(constraints.TimeDerivative(previous_.t)) +
                                s.lambda.dot(constraints.TimeDerivative(s.t)));
    }
  }
  x_previous_ = x;
  previous_ = s;
  if (last_time_ >= 0 && s.t < last_time_ + interval_ * (1 - 1e-9) && s.t < model_.scene().dynamic.end_time) return;
  last_time_ = s.t;
  const Scene& scene = model_.scene();
  const double kinetic = system_.KineticEnergy(s.v);
  const double strain = system_.statics().StrainEnergy(s.q, 1.0);
  const Eigen::Vector3d momentum = system_.Momentum(x, model_.ExpandVelocity(s.v));
  std::vector<double> row = {s.t,         kinetic,     strain,      -work_,
                             dissipated_, drive_work_, kinetic + strain - work_ + dissipated_ - drive_work_,
                             momentum(0), momentum(1), momentum(2)};
  if (!constraints.empty()) {
    Eigen::VectorXd g;
    constraints.Evaluate(s.q, s.t, &g, nullptr);
    row.push_back(g.cwiseAbs().maxCoeff());
    for (int k = 0; k < constraints.num_rows(); ++k) row.push_back(k < s.lambda.size() ? s.lambda(k) : 0.0);
  }
  for (const NodeRef& node : scene.output.nodes) {
    const int v = model_.RawIndex(node, 0);
    row.push_back(x(v) - model_.reference()(v));
    row.push_back(x(v + 1) - model_.reference()(v + 1));
  }
  for (int b : scene.output.bodies) {
    for (int c = 0; c < 3; ++c) row.push_back(x(model_.BodyRawIndex(b, c)));
  }
  for (const RelativeOutput& r : scene.output.relative) {
    const int v = model_.RawIndex(r.node, 0), body = model_.BodyRawIndex(r.body, 0);
    const Eigen::Vector2d local = Rotate(-x(body + 2), x.segment<2>(v) - x.segment<2>(body));
    const Eigen::Vector2d local_ref = Rotate(-model_.reference()(body + 2),
                                             model_.reference().segment<2>(v) - model_.reference().segment<2>(body));
    row.push_back(local.x() - local_ref.x());
    row.push_back(local.y() - local_ref.y());
  }
  if (csv_.is_open()) {
    for (size_t k = 0; k < row.size(); ++k) csv_ << (k ? "," : "") << row[k];
    csv_ << "\n" << std::flush;
    if (!csv_) throw std::runtime_error("cannot write " + directory_ + "/time_series.csv");
  }
  for (const double e : {kinetic, strain, std::abs(work_), dissipated_, std::abs(drive_work_)}) {
    energy_in_play_ = std::max(energy_in_play_, e);
  }
  const double total = row[kTotalColumn];
  rows_.push_back(std::move(row));
  if (scene.output.vtk && !directory_.empty()) WriteVtk(s, x);
  if (energy_in_play_ > 0) {
    balance_error_ = std::max(balance_error_, std::abs(total - rows_[0][kTotalColumn]) / energy_in_play_);
  }
  if (balance_error_ > kDivergence) {
    std::ostringstream reason;
    reason << "the energy balance is lost (error " << balance_error_ << " of the energy in play) at t = " << s.t
           << ": the run diverged or its step is far too large";
    throw StopRun{reason.str()};
  }
}

void DynamicRecorder::WriteVtk(const DynamicState& s, const Eigen::VectorXd& x) {
  const Scene& scene = model_.scene();
  std::vector<Eigen::Vector2d> points;
  std::vector<int> line_ends;
  for (size_t b = 0; b < scene.beams.size(); ++b) {
    const double l = scene.beams[b].length / scene.beams[b].elements;
    for (int e = 0; e < scene.beams[b].elements; ++e) {
      const int v0 = model_.RawIndex(static_cast<int>(b), e, 0), v1 = model_.RawIndex(static_cast<int>(b), e + 1, 0);
      for (int k = (e == 0 ? 0 : 1); k <= kVtkSamples; ++k) {
        const double u = static_cast<double>(k) / kVtkSamples;
        const double h1 = 1 - 3 * u * u + 2 * u * u * u, h2 = u - 2 * u * u + u * u * u;
        const double h3 = 3 * u * u - 2 * u * u * u, h4 = -u * u + u * u * u;
        points.push_back(h1 * x.segment<2>(v0) + h2 * l * x.segment<2>(v0 + 2) + h3 * x.segment<2>(v1) +
                         h4 * l * x.segment<2>(v1 + 2));
      }
    }
    line_ends.push_back(static_cast<int>(points.size()));
  }
  for (size_t b = 0; b < scene.bodies.size(); ++b) {
    points.push_back(x.segment<2>(model_.BodyRawIndex(static_cast<int>(b), 0)));
  }
  std::ostringstream out;
  out << std::setprecision(12) << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\">\n<PolyData>\n"
      << "<Piece NumberOfPoints=\"" << points.size() << "\" NumberOfVerts=\"" << scene.bodies.size()
      << "\" NumberOfLines=\"" << line_ends.size() << "\">\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const Eigen::Vector2d& p : points) out << p.x() << " " << p.y() << " 0\n";
  out << "</DataArray>\n</Points>\n<Verts>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n";
  for (size_t b = 0; b < scene.bodies.size(); ++b) out << line_ends.back() + static_cast<int>(b) << "\n";
  out << "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
  for (size_t b = 0; b < scene.bodies.size(); ++b) out << b + 1 << "\n";
  out << "</DataArray>\n</Verts>\n<Lines>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n";
  for (int p = 0; p < (line_ends.empty() ? 0 : line_ends.back()); ++p) out << p << "\n";
  out << "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
  for (int end : line_ends) out << end << "\n";
  out << "</DataArray>\n</Lines>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06zu.vtp", vtk_files_.size());
  WriteFileAtomically(directory_ + "/vtk/" + name, out.str());
  vtk_files_.emplace_back(s.t, name);
  if (vtk_files_.size() % 100 == 0) WriteSeries();  // a killed run still has most of its series
}

void DynamicRecorder::WriteSeries() const {
  std::ostringstream out;
  out << std::setprecision(17) << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (const auto& [t, name] : vtk_files_) out << "<DataSet timestep=\"" << t << "\" file=\"vtk/" << name << "\"/>\n";
  out << "</Collection>\n</VTKFile>\n";
  WriteFileAtomically(directory_ + "/series.pvd", out.str());
}

double DynamicRecorder::EnergyDrift() const {
  if (rows_.empty()) return 0;
  const int total = Column("total"), kinetic = Column("kinetic");
  double drift = 0, scale = std::abs(rows_[0][total]);
  for (const auto& row : rows_) {
    drift = std::max(drift, std::abs(row[total] - rows_[0][total]));
    scale = std::max(scale, row[kinetic]);
  }
  return scale > 0 ? drift / scale : drift;
}

Eigen::Vector2d DynamicRecorder::MomentumDrift() const {
  Eigen::Vector2d drift = Eigen::Vector2d::Zero();
  if (rows_.empty()) return drift;
  const int px = Column("momentum_x"), L = Column("angular_momentum");
  for (const auto& row : rows_) {
    drift(0) = std::max(drift(0), std::hypot(row[px] - rows_[0][px], row[px + 1] - rows_[0][px + 1]));
    drift(1) = std::max(drift(1), std::abs(row[L] - rows_[0][L]));
  }
  return drift;
}

void DynamicRecorder::Write(const DynamicSummary& summary) const {
  if (directory_.empty()) return;
  const DynamicOptions& options = model_.scene().dynamic;
  if (model_.scene().output.vtk) WriteSeries();
  nlohmann::ordered_json json;
  json["status"] = StatusName(summary.status);
  json["usable"] = summary.usable();
  json["message"] = summary.message;
  if (!summary.warning.empty()) json["warning"] = summary.warning;
  json["integrator"] = kIntegratorNames[static_cast<int>(options.integrator)];
  if (options.integrator == DynamicOptions::Integrator::kGeneralizedAlpha) json["rho_infinity"] = options.rho_infinity;
  json["time_reached"] = summary.time_reached;
  json["steps"] = summary.steps;
  json["rejected_steps"] = summary.rejected_steps;
  json["iterations"] = summary.iterations;
  json["factorizations"] = summary.factorizations;
  json["force_evaluations"] = summary.force_evaluations;
  if (summary.omega_max > 0) json["omega_max"] = summary.omega_max;
  json["wall_time_s"] = summary.wall_time_seconds;
  json["energy_drift"] = EnergyDrift();
  const Eigen::Vector2d momentum = MomentumDrift();
  json["linear_momentum_drift"] = momentum(0);
  json["angular_momentum_drift"] = momentum(1);
  WriteFileAtomically(directory_ + "/summary.json", json.dump(2) + "\n");
}

}  // namespace ancf
