#include "ancf/io/static_output.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include <ancf/input_error.h>

#include "io/csv.h"
#include "io/summary_file.h"
#include "io/vtk_files.h"

namespace ancf {
namespace {

std::string NodeLabel(const Model& model, const NodeRef& ref) {
  return model.beams()[ref.beam].name + "_" + std::to_string(ref.node);
}

// One frame per converged point of the path, its timestep the load factor, or on an arc-length
// path (whose load factor turns back) the path length: ParaView's timesteps must increase.
void WriteLoadPathSeries(const Model& model, const StaticSummary& summary, const std::string& directory) {
  VtkSeries series(directory, "load_path", "load_path.pvd");
  const bool arc = summary.path.back().path_length > 0;
  for (const PathPoint& point : summary.path) {
    series.Add(arc ? point.path_length : point.load_factor, model, model.Expand(point.q, point.load_factor));
  }
  series.WriteCollection();
}

// The amplitude that makes the largest nodal displacement of `shape` (raw coordinates)
// kModeAmplitude times the structure's size.
constexpr double kModeAmplitude = 0.1;
double ModeScale(const Model& model, const Eigen::VectorXd& shape) {
  double largest = 0;
  for (size_t b = 0; b < model.beams().size(); ++b) {
    for (int node = 0; node <= model.beams()[b].elements; ++node) {
      largest = std::max(largest, shape.segment<2>(model.RawIndex(static_cast<int>(b), node, 0)).norm());
    }
  }
  return largest > 0 ? kModeAmplitude * model.length_scale() / largest : 0.0;
}

// Per column k of `shapes` (the `count` first), a VTK series NAME_KK.pvd of kModeFrames frames
// about the summary's state (WriteModeSeries).
void WriteShapeSeries(const Model& model, const StaticSummary& summary, const Eigen::MatrixXd& shapes, int count,
                      const char* name, const std::string& directory) {
  const Eigen::VectorXd state = model.Expand(summary.q(), summary.load_factor);
  count = std::min<int>(count, static_cast<int>(shapes.cols()));
  for (int k = 0; k < count; ++k) {
    char series_name[48];
    std::snprintf(series_name, sizeof series_name, "%s_%02d", name, k + 1);
    const Eigen::VectorXd shape = model.ExpandVelocity(shapes.col(k));
    const double a = ModeScale(model, shape);
    VtkSeries series(directory, series_name, std::string(series_name) + ".pvd");
    for (int j = 0; j < kModeFrames; ++j) {
      const double phase = static_cast<double>(j) / kModeFrames;
      series.Add(phase, model, state + a * std::sin(2 * M_PI * phase) * shape);
    }
    series.WriteCollection();
  }
}

// Per shape and node, the shape in raw coordinates (T phi).
std::string ShapesCsv(const Model& model, const Eigen::MatrixXd& shapes, int count) {
  const std::vector<BeamSpec>& beams = model.beams();
  std::ostringstream out;
  out << std::setprecision(17) << "mode,beam,node,x,y,slope_x,slope_y\n";
  for (int k = 0; k < count; ++k) {
    const Eigen::VectorXd x = model.ExpandVelocity(shapes.col(k));
    for (size_t b = 0; b < beams.size(); ++b) {
      for (int node = 0; node <= beams[b].elements; ++node) {
        const int v = model.RawIndex(static_cast<int>(b), node, 0);
        out << k + 1 << "," << CsvField(beams[b].name) << "," << node;
        for (int c = 0; c < 4; ++c) out << "," << x(v + c);
        out << "\n";
      }
    }
  }
  return out.str();
}

}  // namespace

StaticResults ComputeResults(const Model& model, const std::vector<NodeRef>& nodes, const StaticSummary& summary) {
  StaticResults results;
  std::vector<Eigen::Vector2d> slope;  // each tracked node's slope at the previous point
  for (const NodeRef& ref : nodes) {
    results.tracked.push_back({ref, {}, {}});
    slope.push_back(model.reference().segment<2>(model.RawIndex(ref, kSlopeX)));
  }
  for (const PathPoint& point : summary.path) {
    const Eigen::VectorXd x = model.Expand(point.q, point.load_factor);
    for (size_t k = 0; k < results.tracked.size(); ++k) {
      NodeHistory& history = results.tracked[k];
      const int v = model.RawIndex(history.node, 0);
      // Each step turns a slope by less than pi, so summing the turns unwraps the angle.
      const double turn = TurnAngle(slope[k], x.segment<2>(v + 2));
      slope[k] = x.segment<2>(v + 2);
      history.displacement.push_back(x.segment<2>(v) - model.reference().segment<2>(v));
      history.rotation.push_back((history.rotation.empty() ? 0.0 : history.rotation.back()) + turn);
    }
  }
  return results;
}

void WriteStaticResults(const Model& model, const OutputSpec& output, const StaticSummary& summary,
                        const StaticResults& results, const std::string& directory) {
  const std::vector<BeamSpec>& beams = model.beams();
  const std::vector<NodeHistory>& tracked = results.tracked;
  const bool driven = model.driven().has_value();
  const Eigen::VectorXd x = model.Expand(summary.q(), summary.load_factor);

  nlohmann::ordered_json json;
  json["status"] = StatusName(summary.status);
  json["usable"] = summary.usable();
  json["message"] = summary.message;
  if (!summary.warning.empty()) json["warning"] = summary.warning;
  json["solver"] = summary.solver;
  json["load_factor"] = summary.load_factor;
  json["steps"] = summary.steps;
  json["rejected_steps"] = summary.rejected_steps;
  json["iterations"] = summary.iterations;
  json["residual_norm"] = summary.residual_norm;
  json["force_scale"] = summary.force_scale;
  json["wall_time_s"] = summary.wall_time_seconds;
  json["dofs"] = model.num_dofs();
  json["elements"] = model.elements().size();
  json["nodes"] = nlohmann::json::array();
  for (const NodeHistory& h : tracked) {
    const int v = model.RawIndex(h.node, 0);
    json["nodes"].push_back({{"beam", beams[h.node.beam].name},
                             {"node", h.node.node},
                             {"position", {x(v), x(v + 1)}},
                             {"displacement", {h.displacement.back().x(), h.displacement.back().y()}},
                             {"rotation", h.rotation.back()}});
  }
  if (driven) json["reaction"] = summary.path.back().reaction;
  json["negative_pivots"] = summary.path.back().negative_pivots;
  json["critical_points"] = nlohmann::json::array();
  for (const CriticalPoint& c : summary.critical_points) {
    json["critical_points"].push_back({{"kind", kCriticalPointNames[static_cast<int>(c.kind)]},
                                       {"load_factor", c.load_factor},
                                       {"after_step", c.after},
                                       {"negative_pivots_before", c.negative_pivots_before},
                                       {"negative_pivots_after", c.negative_pivots_after},
                                       {"load_alignment", c.load_alignment}});
  }

  std::ostringstream out;
  out << std::setprecision(17);
  if (output.shape) {
    out << "beam,node,x,y,slope_x,slope_y\n";
    for (size_t b = 0; b < beams.size(); ++b) {
      for (int node = 0; node <= beams[b].elements; ++node) {
        const int v = model.RawIndex(static_cast<int>(b), node, 0);
        out << CsvField(beams[b].name) << "," << node;
        for (int c = 0; c < 4; ++c) out << "," << x(v + c);
        out << "\n";
      }
    }
    WriteFileAtomically(directory + "/shape.csv", out.str());
  }
  if (output.load_path) {
    out.str("");
    const bool arc = summary.path.size() > 1 && summary.path.back().path_length > 0;
    std::vector<std::string> header = {"step", "load_factor", "iterations", "residual_norm", "negative_pivots"};
    if (arc) header.push_back("path_length");
    for (const NodeHistory& h : tracked) {
      for (const char* c : {"_ux", "_uy", "_rotation"}) header.push_back(NodeLabel(model, h.node) + c);
    }
    if (driven) {
      header.push_back("reaction_" + NodeLabel(model, model.driven()->node) + "_" +
                       kCoordinateNames[model.driven()->coordinate]);
    }
    out << CsvRow(header);
    for (size_t k = 0; k < summary.path.size(); ++k) {
      const PathPoint& point = summary.path[k];
      out << k << "," << point.load_factor << "," << point.iterations << "," << point.residual_norm << ","
          << point.negative_pivots;
      if (arc) out << "," << point.path_length;
      for (const NodeHistory& h : tracked) {
        out << "," << h.displacement[k].x() << "," << h.displacement[k].y() << "," << h.rotation[k];
      }
      if (driven) out << "," << point.reaction;
      out << "\n";
    }
    WriteFileAtomically(directory + "/load_path.csv", out.str());
  }
  if (output.vtk) WriteLoadPathSeries(model, summary, directory);
  // Last: a summary on disk means the files it describes are there.
  WriteSummaryFile(directory, json);
}

std::string ModesStateDescription(const Model& model, const StaticSummary& summary) {
  std::ostringstream out;
  out << std::setprecision(10);
  if (model.loads().empty() && !model.driven()) {
    out << "about the reference state (unloaded)";
  } else if (summary.usable()) {
    out << "about the equilibrium at load factor " << summary.load_factor << " reached by the static path (status "
        << StatusName(summary.status) << ")";
  } else {
    out << "about the last converged state of the static path, at load factor " << summary.load_factor
        << " (the path's status: " << StatusName(summary.status) << ")";
  }
  return out.str();
}

void WriteModes(const Model& model, const StaticSummary& summary, const Modes& modes, int count,
                const std::string& warning, const std::string& directory) {
  count = std::min<int>(count, static_cast<int>(modes.omega.size()));
  std::ostringstream out;
  out << std::setprecision(17) << "mode,omega,frequency,omega_squared,kind\n";
  nlohmann::ordered_json json;
  json["status"] = StatusName(summary.status);
  json["about_load_factor"] = summary.load_factor;
  json["about"] = ModesStateDescription(model, summary);
  json["method"] = modes.method;
  json["unstable_modes"] = modes.unstable;
  if (!warning.empty()) json["warning"] = warning;
  json["omega"] = nlohmann::json::array();
  json["kinds"] = nlohmann::json::array();
  for (int k = 0; k < count; ++k) {
    const char* kind = kModeKindNames[static_cast<int>(modes.kinds[k])];
    out << k + 1 << "," << modes.omega(k) << "," << modes.omega(k) / (2 * M_PI) << "," << modes.omega_squared(k) << ","
        << kind << "\n";
    json["omega"].push_back(modes.omega(k));
    json["kinds"].push_back(kind);
  }
  WriteFileAtomically(directory + "/modes.csv", out.str());
  WriteFileAtomically(directory + "/mode_shapes.csv", ShapesCsv(model, modes.shapes, count));
  WriteFileAtomically(directory + "/modes.json", json.dump(2) + "\n");
}

void WriteModeSeries(const Model& model, const StaticSummary& summary, const Modes& modes, int count,
                     const std::string& directory) {
  WriteShapeSeries(model, summary, modes.shapes, count, "mode", directory);
}

void WriteBuckling(const Model& model, const StaticSummary& summary, const Buckling& buckling, bool vtk,
                   const std::string& directory) {
  const int count = static_cast<int>(buckling.factors.size());
  std::ostringstream out;
  out << std::setprecision(17) << "mode,load_factor,factor,kind\n";
  nlohmann::ordered_json json;
  json["status"] = StatusName(summary.status);
  json["base_state"] = ModesStateDescription(model, summary);
  json["base_load_factor"] = buckling.base_load_factor;
  json["method"] = buckling.method;
  json["difference_step"] = buckling.step;
  json["reversed_factors_below_highest"] = buckling.reversed;
  if (!buckling.warning.empty()) json["warning"] = buckling.warning;
  json["load_factors"] = nlohmann::json::array();
  json["factors"] = nlohmann::json::array();
  for (int k = 0; k < count; ++k) {
    out << k + 1 << "," << buckling.load_factors(k) << "," << buckling.factors(k) << ",buckling\n";
    json["load_factors"].push_back(buckling.load_factors(k));
    json["factors"].push_back(buckling.factors(k));
  }
  WriteFileAtomically(directory + "/buckling.csv", out.str());
  WriteFileAtomically(directory + "/buckling_shapes.csv", ShapesCsv(model, buckling.shapes, count));
  if (vtk) WriteShapeSeries(model, summary, buckling.shapes, count, "buckling", directory);
  WriteFileAtomically(directory + "/buckling.json", json.dump(2) + "\n");
}

}  // namespace ancf
