#pragma once

// VTK files for ParaView, one writer for every analysis (docs/dynamics.md, "Outputs";
// docs/static-solver.md, "Outputs"): a frame is a PolyData file (.vtp) with the beams as
// polylines sampled along their cubics and the bodies as vertices, carrying point data
// (displacement, velocity, axial strain, curvature, axial force, bending moment, direction)
// and cell data (beam, body); a series is a collection (.pvd) of frames.

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include <ancf/model/model.h>

namespace ancf {

// Points per element along the cubic (plus the start node).
inline constexpr int kVtkSamplesPerElement = 4;

// The .vtp text of raw state x; `x_dot` (raw velocities) adds the velocity array.
std::string VtpFrame(const Model& model, const Eigen::VectorXd& x, const Eigen::VectorXd* x_dot = nullptr);

// A series of frames: each frame in DIRECTORY/vtk/PREFIX_NNNNNN.vtp, the collection in
// DIRECTORY/PVD listing them with their timestep (time, load factor or phase). Every file is
// written atomically.
class VtkSeries {
 public:
  // @throws std::runtime_error when DIRECTORY/vtk cannot be created.
  VtkSeries(std::string directory, std::string prefix, std::string pvd);
  void Add(double timestep, const Model& model, const Eigen::VectorXd& x, const Eigen::VectorXd* x_dot = nullptr);
  // Deletes the last frame (a sample whose row could not be written).
  void RemoveLast();
  void WriteCollection() const;
  size_t size() const { return frames_.size(); }

 private:
  std::string directory_, prefix_, pvd_;
  std::vector<std::pair<double, std::string>> frames_;  // timestep, file relative to the .pvd
};

}  // namespace ancf
