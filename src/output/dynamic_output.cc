#include "output/dynamic_output.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include <nlohmann/json.hpp>

#include "assembly/mass_matrix.h"
#include "output/static_output.h"

namespace ancf {

DynamicRecorder::DynamicRecorder(const Model& model)
    : model_(model), system_(model), M_(AssembleMassMatrix(model)),
      interval_(model.scene().dynamic.output_interval) {}

void DynamicRecorder::Observe(const DynamicState& s) {
  const Eigen::VectorXd x = model_.Expand(s.q, 1.0);
  if (x_previous_.size() > 0) work_ += system_.LoadWork(x_previous_, x);
  x_previous_ = x;
  if (last_time_ >= 0 && s.t < last_time_ + interval_ * (1 - 1e-9) && s.t < model_.scene().dynamic.end_time) return;
  last_time_ = s.t;
  const double kinetic = 0.5 * s.v.dot(M_ * s.v);
  const double strain = system_.StrainEnergy(s.q, 1.0);
  std::vector<double> row = {s.t, kinetic, strain, -work_, kinetic + strain - work_};
  for (const NodeRef& node : model_.scene().output.nodes) {
    const int v = model_.RawIndex(node, 0);
    row.push_back(x(v) - model_.reference()(v));
    row.push_back(x(v + 1) - model_.reference()(v + 1));
  }
  rows_.push_back(row);
}

double DynamicRecorder::EnergyDrift() const {
  if (rows_.empty()) return 0;
  double drift = 0, scale = std::abs(rows_[0][4]);
  for (const auto& row : rows_) {
    drift = std::max(drift, std::abs(row[4] - rows_[0][4]));
    scale = std::max(scale, row[1]);
  }
  return scale > 0 ? drift / scale : drift;
}

void DynamicRecorder::Write(const DynamicSummary& summary, const std::string& directory) const {
  std::ostringstream out;
  out << std::setprecision(17) << "t,kinetic,strain,potential,total";
  for (const NodeRef& node : model_.scene().output.nodes) {
    const std::string label = model_.scene().beams[node.beam].name + "_" + std::to_string(node.node);
    out << "," << label << "_ux," << label << "_uy";
  }
  out << "\n";
  for (const auto& row : rows_) {
    for (size_t k = 0; k < row.size(); ++k) out << (k ? "," : "") << row[k];
    out << "\n";
  }
  WriteFileAtomically(directory + "/time_series.csv", out.str());
  nlohmann::ordered_json json;
  json["status"] = StatusName(summary.status);
  json["usable"] = summary.usable();
  json["message"] = summary.message;
  json["integrator"] = "generalized_alpha";
  json["rho_infinity"] = model_.scene().dynamic.rho_infinity;
  json["time_reached"] = summary.time_reached;
  json["steps"] = summary.steps;
  json["rejected_steps"] = summary.rejected_steps;
  json["iterations"] = summary.iterations;
  json["wall_time_s"] = summary.wall_time_seconds;
  json["energy_drift"] = EnergyDrift();
  WriteFileAtomically(directory + "/summary.json", json.dump(2) + "\n");
}

}  // namespace ancf
