#include "io/vtk_files.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <sys/stat.h>

#include <ancf/io/result_files.h>

#include "model/beam_sampling.h"

namespace ancf {
namespace {

// Every array of one frame, point by point: beams' samples first, then the bodies.
struct FramePoints {
  std::vector<Eigen::Vector2d> position, displacement, velocity, direction;
  std::vector<double> strain, curvature, axial_force, bending_moment;
  std::vector<int> line_ends;  // one past each beam's last point
};

void AddSection(const SectionState& s, const Eigen::Vector2d& velocity, FramePoints* f) {
  f->position.push_back(s.position);
  f->displacement.push_back(s.displacement);
  f->velocity.push_back(velocity);
  f->direction.push_back(s.direction);
  f->strain.push_back(s.strain);
  f->curvature.push_back(s.curvature);
  f->axial_force.push_back(s.axial_force);
  f->bending_moment.push_back(s.bending_moment);
}

// r'' jumps at a node between two elements, so curvature and moment differ on its two sides:
// the shared point shows their mean (position, strain and tangent are continuous).
void MergeIntoLast(const SectionState& s, FramePoints* f) {
  f->curvature.back() = 0.5 * (f->curvature.back() + s.curvature);
  f->bending_moment.back() = 0.5 * (f->bending_moment.back() + s.bending_moment);
}

FramePoints Sample(const Model& model, const Eigen::VectorXd& x, const Eigen::VectorXd* x_dot) {
  FramePoints f;
  const std::vector<ModelElement>& elements = model.elements();
  for (size_t k = 0; k < elements.size(); ++k) {
    const bool starts_beam = k == 0 || elements[k].beam != elements[k - 1].beam;
    if (starts_beam && k > 0) f.line_ends.push_back(static_cast<int>(f.position.size()));
    const double l = elements[k].element.parameters().length;
    for (int j = 0; j <= kVtkSamplesPerElement; ++j) {
      const double u = static_cast<double>(j) / kVtkSamplesPerElement;
      const SectionState s = EvaluateSection(model, static_cast<int>(k), x, u);
      if (j == 0 && !starts_beam) {
        MergeIntoLast(s, &f);
        continue;
      }
      const Eigen::Vector2d velocity =
          x_dot ? EvaluateCubic(ElementVector(elements[k], *x_dot), l, u).r : Eigen::Vector2d::Zero();
      AddSection(s, velocity, &f);
    }
  }
  if (!elements.empty()) f.line_ends.push_back(static_cast<int>(f.position.size()));
  for (size_t b = 0; b < model.bodies().size(); ++b) {
    const int v = model.BodyRawIndex(static_cast<int>(b), 0);
    SectionState s;
    s.position = x.segment<2>(v);
    s.displacement = s.position - model.reference().segment<2>(v);
    s.direction = Eigen::Vector2d(std::cos(x(v + 2)), std::sin(x(v + 2)));  // the body's orientation, for glyphs
    AddSection(s, x_dot ? Eigen::Vector2d(x_dot->segment<2>(v)) : Eigen::Vector2d::Zero(), &f);
  }
  return f;
}

void Vectors(std::ostream& out, const char* name, const std::vector<Eigen::Vector2d>& values) {
  out << "<DataArray type=\"Float64\" Name=\"" << name << "\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const Eigen::Vector2d& p : values) out << p.x() << " " << p.y() << " 0\n";
  out << "</DataArray>\n";
}

void Scalars(std::ostream& out, const char* name, const std::vector<double>& values) {
  out << "<DataArray type=\"Float64\" Name=\"" << name << "\" format=\"ascii\">\n";
  for (const double v : values) out << v << "\n";
  out << "</DataArray>\n";
}

void Integers(std::ostream& out, const char* name, const std::vector<int>& values) {
  out << "<DataArray type=\"Int32\" Name=\"" << name << "\" format=\"ascii\">\n";
  for (const int v : values) out << v << "\n";
  out << "</DataArray>\n";
}

}  // namespace

std::string VtpFrame(const Model& model, const Eigen::VectorXd& x, const Eigen::VectorXd* x_dot) {
  const FramePoints f = Sample(model, x, x_dot);
  const int bodies = static_cast<int>(model.bodies().size());
  const int beam_points = f.line_ends.empty() ? 0 : f.line_ends.back();
  // Cells in VTK's order: the vertices (bodies), then the lines (beams).
  std::vector<int> vert_points, vert_offsets, line_points, cell_beam, cell_body;
  for (int b = 0; b < bodies; ++b) {
    vert_points.push_back(beam_points + b);
    vert_offsets.push_back(b + 1);
    cell_beam.push_back(-1);
    cell_body.push_back(b);
  }
  for (int p = 0; p < beam_points; ++p) line_points.push_back(p);
  for (size_t b = 0; b < f.line_ends.size(); ++b) {
    cell_beam.push_back(static_cast<int>(b));
    cell_body.push_back(-1);
  }
  std::ostringstream out;
  out << std::setprecision(12) << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\">\n<PolyData>\n"
      << "<Piece NumberOfPoints=\"" << f.position.size() << "\" NumberOfVerts=\"" << bodies << "\" NumberOfLines=\""
      << f.line_ends.size() << "\">\n<Points>\n";
  Vectors(out, "Points", f.position);
  out << "</Points>\n<PointData Scalars=\"axial_strain\" Vectors=\"displacement\">\n";
  Vectors(out, "displacement", f.displacement);
  if (x_dot) Vectors(out, "velocity", f.velocity);
  Scalars(out, "axial_strain", f.strain);
  Scalars(out, "curvature", f.curvature);
  Scalars(out, "axial_force", f.axial_force);
  Scalars(out, "bending_moment", f.bending_moment);
  Vectors(out, "direction", f.direction);
  out << "</PointData>\n<CellData Scalars=\"beam\">\n";
  Integers(out, "beam", cell_beam);
  Integers(out, "body", cell_body);
  out << "</CellData>\n<Verts>\n";
  Integers(out, "connectivity", vert_points);
  Integers(out, "offsets", vert_offsets);
  out << "</Verts>\n<Lines>\n";
  Integers(out, "connectivity", line_points);
  Integers(out, "offsets", f.line_ends);
  out << "</Lines>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  return out.str();
}

VtkSeries::VtkSeries(std::string directory, std::string prefix, std::string pvd)
    : directory_(std::move(directory)), prefix_(std::move(prefix)), pvd_(std::move(pvd)) {
  if (::mkdir((directory_ + "/vtk").c_str(), 0755) != 0 && errno != EEXIST) {
    throw std::runtime_error("cannot create " + directory_ + "/vtk: " + SystemError());
  }
}

void VtkSeries::Add(double timestep, const Model& model, const Eigen::VectorXd& x, const Eigen::VectorXd* x_dot) {
  char name[96];
  std::snprintf(name, sizeof name, "vtk/%s_%06zu.vtp", prefix_.c_str(), frames_.size());
  WriteFileAtomically(directory_ + "/" + name, VtpFrame(model, x, x_dot));
  frames_.emplace_back(timestep, name);
}

void VtkSeries::RemoveLast() {
  std::remove((directory_ + "/" + frames_.back().second).c_str());
  frames_.pop_back();
}

void VtkSeries::WriteCollection() const {
  std::ostringstream out;
  out << std::setprecision(17)
      << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (const auto& [t, name] : frames_) out << "<DataSet timestep=\"" << t << "\" file=\"" << name << "\"/>\n";
  out << "</Collection>\n</VTKFile>\n";
  WriteFileAtomically(directory_ + "/" + pvd_, out.str());
}

}  // namespace ancf
