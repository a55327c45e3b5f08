#include "ancf/io/dynamic_output.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include <ancf/io/result_files.h>

#include "common/planar.h"
#include "io/csv.h"
#include "io/summary_file.h"
#include "io/vtk_files.h"

namespace ancf {
namespace {

std::string NodeLabel(const Model& model, const NodeRef& node) {
  return model.beams()[node.beam].name + "_" + std::to_string(node.node);
}

// The tracked nodes' and bodies' values in the last sampled state, as the static summary has
// them.
void AddFinalValues(const Model& model, const OutputSpec& output, const Eigen::VectorXd& x,
                    nlohmann::ordered_json* json) {
  const Eigen::VectorXd& reference = model.reference();
  (*json)["nodes"] = nlohmann::json::array();
  for (const NodeRef& node : output.nodes) {
    const int v = model.RawIndex(node, 0);
    (*json)["nodes"].push_back({{"beam", model.beams()[node.beam].name},
                                {"node", node.node},
                                {"position", {x(v), x(v + 1)}},
                                {"displacement", {x(v) - reference(v), x(v + 1) - reference(v + 1)}}});
  }
  (*json)["bodies"] = nlohmann::json::array();
  for (int b : output.bodies) {
    const int v = model.BodyRawIndex(b, 0);
    (*json)["bodies"].push_back({{"body", model.bodies()[b].name}, {"x", x(v)}, {"y", x(v + 1)}, {"angle", x(v + 2)}});
  }
}

}  // namespace

DynamicRecorder::DynamicRecorder(const Model& model, const OutputSpec& output, const std::string& directory)
    : model_(model), output_(output), directory_(directory) {
  columns_ = {"t",          "kinetic", "strain",     "potential",  "dissipated",
              "drive_work", "total",   "momentum_x", "momentum_y", "angular_momentum"};
  const std::vector<std::string> multipliers = MultiplierNames(model);
  num_multipliers_ = static_cast<int>(multipliers.size());
  if (!multipliers.empty()) {
    columns_.push_back("constraint_violation");
    for (const std::string& name : multipliers) columns_.push_back("lambda_" + name);
  }
  for (const NodeRef& node : output_.nodes) {
    columns_.push_back(NodeLabel(model, node) + "_ux");
    columns_.push_back(NodeLabel(model, node) + "_uy");
  }
  for (int b : output_.bodies) {
    for (const char* c : {"_x", "_y", "_angle"}) columns_.push_back(model.bodies()[b].name + c);
  }
  for (const RelativeOutput& r : output_.relative) {
    const std::string label = NodeLabel(model, r.node) + "_in_" + model.bodies()[r.body].name;
    columns_.push_back(label + "_ux");
    columns_.push_back(label + "_uy");
  }
  if (directory_.empty()) return;
  csv_ = RowFile(directory_ + "/time_series.csv");
  csv_.Append(CsvRow(columns_));
  if (output_.vtk) vtk_ = std::make_unique<VtkSeries>(directory_, "frame", "series.pvd");
}

DynamicRecorder::~DynamicRecorder() = default;

int DynamicRecorder::Column(const std::string& name) const {
  const auto found = std::find(columns_.begin(), columns_.end(), name);
  return found == columns_.end() ? -1 : static_cast<int>(found - columns_.begin());
}

void DynamicRecorder::Observe(const DynamicState& s) {
  if (!s.sampled) return;
  const Eigen::VectorXd x = model_.Expand(s.q, 1.0);
  const EnergySample& e = s.energy;
  std::vector<double> row = {s.t,          e.kinetic, e.strain,      e.potential,   e.dissipated,
                             e.drive_work, e.total,   e.momentum(0), e.momentum(1), e.momentum(2)};
  if (num_multipliers_ > 0) {
    row.push_back(e.constraint_violation);
    for (int k = 0; k < num_multipliers_; ++k) row.push_back(k < s.lambda.size() ? s.lambda(k) : 0.0);
  }
  const Eigen::VectorXd& reference = model_.reference();
  for (const NodeRef& node : output_.nodes) {
    const int v = model_.RawIndex(node, 0);
    row.push_back(x(v) - reference(v));
    row.push_back(x(v + 1) - reference(v + 1));
  }
  for (int b : output_.bodies) {
    for (int c = 0; c < 3; ++c) row.push_back(x(model_.BodyRawIndex(b, c)));
  }
  for (const RelativeOutput& r : output_.relative) {
    const int v = model_.RawIndex(r.node, 0), body = model_.BodyRawIndex(r.body, 0);
    const Eigen::Vector2d local = Rotate(-x(body + 2), x.segment<2>(v) - x.segment<2>(body));
    const Eigen::Vector2d local_ref =
        Rotate(-reference(body + 2), reference.segment<2>(v) - reference.segment<2>(body));
    row.push_back(local.x() - local_ref.x());
    row.push_back(local.y() - local_ref.y());
  }
  if (!directory_.empty()) {
    try {
      WriteSample(s, x, row);
    } catch (const std::runtime_error& error) {
      // The run cannot go on without its results: stop it here, keeping what was written.
      output_error_ = error.what();
      throw StopRun{output_error_};
    }
  }
  rows_.push_back(std::move(row));
  last_x_ = x;
}

// The frame first, then the row: a sample is on disk when its row is, and a row that cannot
// be written takes its frame back, so frames and rows always match.
void DynamicRecorder::WriteSample(const DynamicState& s, const Eigen::VectorXd& x, const std::vector<double>& row) {
  if (vtk_) {
    const Eigen::VectorXd x_dot = model_.ExpandVelocity(s.v);
    vtk_->Add(s.t, model_, x, &x_dot);
  }
  std::ostringstream line;
  line << std::setprecision(17);
  for (size_t k = 0; k < row.size(); ++k) line << (k ? "," : "") << row[k];
  try {
    csv_.Append(line.str() + "\n");
  } catch (const std::runtime_error&) {
    if (vtk_) vtk_->RemoveLast();
    throw;
  }
  if (vtk_ && vtk_->size() % 100 == 0) vtk_->WriteCollection();  // a killed run keeps most of its series
}

void DynamicRecorder::Write(const DynamicSummary& summary, const DynamicOptions& options) const {
  if (directory_.empty()) return;
  if (vtk_) vtk_->WriteCollection();
  nlohmann::ordered_json json;
  json["status"] = StatusName(summary.status);
  json["usable"] = summary.usable();
  json["message"] = summary.message;
  if (!summary.warning.empty()) json["warning"] = summary.warning;
  json["integrator"] = IntegratorName(options.integrator);
  if (options.integrator == DynamicOptions::Integrator::kGeneralizedAlpha) json["rho_infinity"] = options.rho_infinity;
  json["time_reached"] = summary.time_reached;
  json["step_control"] = summary.error_controlled ? "error" : "fixed";
  if (summary.error_controlled) {
    json["relative_tolerance"] = options.relative_tolerance;
    json["absolute_tolerance"] = options.absolute_tolerance;
  }
  if (options.integrator == DynamicOptions::Integrator::kEnergyMomentum) {
    json["numerical_dissipation"] = options.numerical_dissipation;
  }
  json["steps"] = summary.steps;
  json["rejected_steps"] = summary.rejected_steps;
  json["energy_rejected_steps"] = summary.energy_rejected_steps;
  json["smallest_step"] = summary.smallest_step;
  json["largest_step"] = summary.largest_step;
  json["iterations"] = summary.iterations;
  json["factorizations"] = summary.factorizations;
  json["force_evaluations"] = summary.force_evaluations;
  if (summary.omega_max > 0) json["omega_max"] = summary.omega_max;
  json["wall_time_s"] = summary.wall_time_seconds;
  json["dofs"] = model_.num_dofs();
  json["elements"] = model_.elements().size();
  if (last_x_.size() > 0) AddFinalValues(model_, output_, last_x_, &json);
  json["energy_drift"] = summary.energy_drift;
  // A drift measures the integrator only where the momentum is conserved.
  const std::string linear = MomentumNotConserved(model_, options, false);
  const std::string angular = MomentumNotConserved(model_, options, true);
  if (linear.empty()) json["linear_momentum_drift"] = summary.linear_momentum_drift;
  if (angular.empty()) json["angular_momentum_drift"] = summary.angular_momentum_drift;
  if (!linear.empty()) {
    json["momentum_drift"] = "omitted: the model has " + linear;
  } else if (!angular.empty()) {
    json["momentum_drift"] = "angular omitted: the model has " + angular;
  }
  WriteSummaryFile(directory_, json);
}

}  // namespace ancf
