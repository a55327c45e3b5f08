#include "ancf/io/dynamic_output.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <sys/stat.h>

#include <nlohmann/json.hpp>

#include <ancf/io/result_files.h>

#include "common/planar.h"

namespace ancf {
namespace {

constexpr int kVtkSamples = 4;  // points per element along the cubic shape functions

std::string NodeLabel(const Model& model, const NodeRef& node) {
  return model.beams()[node.beam].name + "_" + std::to_string(node.node);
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
  std::string header;
  for (size_t k = 0; k < columns_.size(); ++k) header += (k ? "," : "") + columns_[k];
  csv_.Append(header + "\n");
  if (output_.vtk && ::mkdir((directory_ + "/vtk").c_str(), 0755) != 0 && errno != EEXIST) {
    throw std::runtime_error("cannot create " + directory_ + "/vtk: " + SystemError());
  }
}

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
}

// The frame first, then the row: a sample is on disk when its row is, and a row that cannot
// be written takes its frame back, so frames and rows always match.
void DynamicRecorder::WriteSample(const DynamicState& s, const Eigen::VectorXd& x, const std::vector<double>& row) {
  if (output_.vtk) WriteVtk(s, x);
  std::ostringstream line;
  line << std::setprecision(17);
  for (size_t k = 0; k < row.size(); ++k) line << (k ? "," : "") << row[k];
  try {
    csv_.Append(line.str() + "\n");
  } catch (const std::runtime_error&) {
    if (output_.vtk) DropLastFrame();
    throw;
  }
  if (output_.vtk && vtk_files_.size() % 100 == 0) WriteSeries();  // a killed run keeps most of its series
}

void DynamicRecorder::WriteVtk(const DynamicState& s, const Eigen::VectorXd& x) {
  const std::vector<BeamSpec>& beams = model_.beams();
  const size_t bodies = model_.bodies().size();
  std::vector<Eigen::Vector2d> points;
  std::vector<int> line_ends;
  for (size_t b = 0; b < beams.size(); ++b) {
    for (int e = 0; e < beams[b].elements; ++e) {
      const double l = model_.mesh(static_cast<int>(b)).element_length[e];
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
  for (size_t b = 0; b < bodies; ++b) {
    points.push_back(x.segment<2>(model_.BodyRawIndex(static_cast<int>(b), 0)));
  }
  std::ostringstream out;
  out << std::setprecision(12) << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\">\n<PolyData>\n"
      << "<Piece NumberOfPoints=\"" << points.size() << "\" NumberOfVerts=\"" << bodies << "\" NumberOfLines=\""
      << line_ends.size() << "\">\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const Eigen::Vector2d& p : points) out << p.x() << " " << p.y() << " 0\n";
  out << "</DataArray>\n</Points>\n<Verts>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n";
  for (size_t b = 0; b < bodies; ++b) out << line_ends.back() + static_cast<int>(b) << "\n";
  out << "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
  for (size_t b = 0; b < bodies; ++b) out << b + 1 << "\n";
  out << "</DataArray>\n</Verts>\n<Lines>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n";
  for (int p = 0; p < (line_ends.empty() ? 0 : line_ends.back()); ++p) out << p << "\n";
  out << "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
  for (int end : line_ends) out << end << "\n";
  out << "</DataArray>\n</Lines>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06zu.vtp", vtk_files_.size());
  WriteFileAtomically(directory_ + "/vtk/" + name, out.str());
  vtk_files_.emplace_back(s.t, name);
}

void DynamicRecorder::DropLastFrame() {
  std::remove((directory_ + "/vtk/" + vtk_files_.back().second).c_str());
  vtk_files_.pop_back();
}

void DynamicRecorder::WriteSeries() const {
  std::ostringstream out;
  out << std::setprecision(17)
      << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (const auto& [t, name] : vtk_files_) out << "<DataSet timestep=\"" << t << "\" file=\"vtk/" << name << "\"/>\n";
  out << "</Collection>\n</VTKFile>\n";
  WriteFileAtomically(directory_ + "/series.pvd", out.str());
}

void DynamicRecorder::Write(const DynamicSummary& summary, const DynamicOptions& options) const {
  if (directory_.empty()) return;
  if (output_.vtk) WriteSeries();
  nlohmann::ordered_json json;
  json["status"] = StatusName(summary.status);
  json["usable"] = summary.usable();
  json["message"] = summary.message;
  if (!summary.warning.empty()) json["warning"] = summary.warning;
  json["integrator"] = IntegratorName(options.integrator);
  if (options.integrator == DynamicOptions::Integrator::kGeneralizedAlpha) json["rho_infinity"] = options.rho_infinity;
  json["time_reached"] = summary.time_reached;
  json["steps"] = summary.steps;
  json["rejected_steps"] = summary.rejected_steps;
  json["iterations"] = summary.iterations;
  json["factorizations"] = summary.factorizations;
  json["force_evaluations"] = summary.force_evaluations;
  if (summary.omega_max > 0) json["omega_max"] = summary.omega_max;
  json["wall_time_s"] = summary.wall_time_seconds;
  json["energy_drift"] = summary.energy_drift;
  json["linear_momentum_drift"] = summary.linear_momentum_drift;
  json["angular_momentum_drift"] = summary.angular_momentum_drift;
  WriteFileAtomically(directory_ + "/summary.json", json.dump(2) + "\n");
}

}  // namespace ancf
