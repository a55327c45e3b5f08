#include "ancf/model/model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include <ancf/input_error.h>

#include "common/format.h"
#include "model/beam_mesh.h"

namespace ancf {

// One linear equation sum a_i x_{v_i} = b0 + lambda b1 on raw coordinates.
struct LinearConstraint {
  std::vector<std::pair<int, double>> terms;
  double b0 = 0, b1 = 0;
  std::string path;
  std::string what;
};

namespace {

// A raw coordinate during elimination, in terms of the still-free raw coordinates, and the
// constraints (indices) that shaped that expression, to name them in a conflict.
struct Linear {
  std::map<int, double> terms;
  double c0 = 0, c1 = 0;
  std::set<int> sources;
};

// "supports[0]", "supports[0] and joints[1]", "a, b and c": each item once, in order.
std::string ListPaths(const std::vector<LinearConstraint>& constraints, const std::set<int>& indices,
                      const std::string& except) {
  std::vector<std::string> paths;
  for (int k : indices) {
    const std::string& path = constraints[k].path;
    if (path != except && std::find(paths.begin(), paths.end(), path) == paths.end()) paths.push_back(path);
  }
  std::string out;
  for (size_t k = 0; k < paths.size(); ++k) {
    out += (k == 0 ? "" : k + 1 == paths.size() ? " and " : ", ") + paths[k];
  }
  return out;
}

// Gauss-Jordan elimination of the constraints, one at a time, each solved for its free
// coordinate with the largest coefficient (partial pivoting; ties to the lowest index).
// Constraints touch a few coordinates each, and `users` keeps the substitution local.
class Eliminator {
 public:
  Eliminator(int n, const std::vector<LinearConstraint>& constraints)
      : constraints_(constraints), expr_(n), users_(n), free_(n, true) {
    for (int v = 0; v < n; ++v) {
      expr_[v].terms[v] = 1;
      users_[v].insert(v);
    }
  }

  // Eliminates constraints[index].
  void Apply(int index, double length_scale) {
    const LinearConstraint& c = constraints_[index];
    Linear sum;
    double largest = 0;
    for (const auto& [v, a] : c.terms) {
      largest = std::max(largest, std::abs(a));
      for (const auto& [f, coef] : expr_[v].terms) sum.terms[f] += a * coef;
      sum.c0 += a * expr_[v].c0;
      sum.c1 += a * expr_[v].c1;
      sum.sources.insert(expr_[v].sources.begin(), expr_[v].sources.end());
    }
    const double rhs0 = c.b0 - sum.c0, rhs1 = c.b1 - sum.c1;
    int pivot = -1;
    double pivot_coef = 0;
    // Coefficients that cancel to round-off of the constraint's own are zero (a clamp's
    // direction written through a rigid joint's rotation leaves ~eps-sized remainders).
    for (auto it = sum.terms.begin(); it != sum.terms.end();) {
      if (std::abs(it->second) <= 1e-13 * largest) {
        it = sum.terms.erase(it);
        continue;
      }
      if (std::abs(it->second) > std::abs(pivot_coef)) {
        pivot = it->first;
        pivot_coef = it->second;
      }
      ++it;
    }
    if (pivot < 0) {
      // No free coordinate left: consistent (redundant, dropped) or a conflict. The values
      // compared are positions (up to the structure's size) or slopes (~1), given by the
      // user to ~9 digits at best; 1e-9 of that size tells the two apart.
      const double tolerance = 1e-9 * std::max(1.0, length_scale) * largest;
      if (std::abs(rhs0) <= tolerance && std::abs(rhs1) <= tolerance) return;  // redundant
      const std::string earlier = ListPaths(constraints_, sum.sources, c.path);
      throw InputError(c.path, c.what + " conflicts with " +
                                   (earlier.empty() ? "the supports, joints or driven coordinate before it" : earlier));
    }
    Linear solved;
    for (const auto& [f, coef] : sum.terms) {
      if (f != pivot) solved.terms[f] = -coef / pivot_coef;
    }
    solved.c0 = rhs0 / pivot_coef;
    solved.c1 = rhs1 / pivot_coef;
    solved.sources = std::move(sum.sources);
    solved.sources.insert(index);
    free_[pivot] = false;
    std::set<int> dependents = std::move(users_[pivot]);
    users_[pivot].clear();
    dependents.insert(pivot);
    for (int d : dependents) {
      Linear& target = expr_[d];
      double k = 1;
      if (d != pivot) {
        k = target.terms.at(pivot);
        target.terms.erase(pivot);
      } else {
        target = Linear();
      }
      for (const auto& [f, coef] : solved.terms) {
        target.terms[f] += k * coef;
        users_[f].insert(d);
      }
      target.c0 += k * solved.c0;
      target.c1 += k * solved.c1;
      target.sources.insert(solved.sources.begin(), solved.sources.end());
    }
  }

  const Linear& expr(int v) const { return expr_[v]; }
  bool free(int v) const { return free_[v]; }

 private:
  const std::vector<LinearConstraint>& constraints_;
  std::vector<Linear> expr_;
  std::vector<std::set<int>> users_;
  std::vector<bool> free_;
};

}  // namespace

namespace {

// The supports, joints between nodes and the driven coordinate as linear equations on the raw
// coordinates (Eq. 14 for joints), in the order they were given.
std::vector<LinearConstraint> LinearConstraints(const Model& model) {
  const ModelSpec& spec = model.spec();
  const Eigen::VectorXd& reference = model.reference();
  std::vector<LinearConstraint> constraints;
  auto fix = [&](int v, const std::string& path, const std::string& what) {
    constraints.push_back({{{v, 1.0}}, reference(v), 0.0, path, what});
  };
  for (const JointSpec& joint : spec.joints) {
    const int a = model.RawIndex(joint.a, 0), b = model.RawIndex(joint.b, 0);
    for (int c = 0; c < 2; ++c) constraints.push_back({{{b + c, 1.0}, {a + c, -1.0}}, 0, 0, joint.path, "the joint"});
    if (joint.type == JointSpec::Type::kRigid) {
      const double phi = TurnAngle(reference.segment<2>(a + 2), reference.segment<2>(b + 2));
      const double c = std::cos(phi), s = std::sin(phi);
      constraints.push_back({{{b + 2, 1.0}, {a + 2, -c}, {a + 3, s}}, 0, 0, joint.path, "the joint"});
      constraints.push_back({{{b + 3, 1.0}, {a + 2, -s}, {a + 3, -c}}, 0, 0, joint.path, "the joint"});
    }
  }
  for (const SupportSpec& support : spec.supports) {
    const int v = model.RawIndex(support.node, 0);
    switch (support.type) {
      case SupportSpec::Type::kClamp: {
        fix(v, support.path, "the clamp");
        fix(v + 1, support.path, "the clamp");
        const Eigen::Vector2d t = reference.segment<2>(v + 2);
        constraints.push_back({{{v + 2, -t.y()}, {v + 3, t.x()}}, 0, 0, support.path, "the clamp"});
        break;
      }
      case SupportSpec::Type::kPin:
        fix(v, support.path, "the pin");
        fix(v + 1, support.path, "the pin");
        break;
      case SupportSpec::Type::kFixed:
        for (int c : support.coordinates) fix(v + c, support.path, std::string("fixing ") + kCoordinateNames[c]);
        break;
    }
  }
  if (spec.driven) {
    const DrivenCoordinate& driven = *spec.driven;
    const int v = model.RawIndex(driven.node, driven.coordinate);
    if (driven.target == reference(v)) {
      std::ostringstream value;
      value << driven.target;
      throw InputError(driven.path + ".target",
                       "equals the coordinate's reference value " + value.str() + ": nothing to drive");
    }
    constraints.push_back(
        {{{v, 1.0}}, reference(v), driven.target - reference(v), driven.path, "the driven coordinate"});
  }
  return constraints;
}

}  // namespace

// Steps: number the raw coordinates and place the reference, eliminate the linear
// constraints, then the elements and the loads on them.
Model Model::Build(const ModelSpec& spec) {
  Model model;
  model.spec_ = spec;
  model.LayOut();
  model.Eliminate(LinearConstraints(model));
  model.MakeElements();
  model.MakeLoads();
  return model;
}

void Model::LayOut() {
  int n = 0;
  length_scale_ = 0;
  for (const BeamSpec& beam : spec_.beams) {
    beam_offset_.push_back(n);
    n += 4 * (beam.elements + 1);
    length_scale_ = std::max(length_scale_, beam.length);
    meshes_.push_back(MeshBeam(beam));
  }
  body_offset_ = n;
  n += 3 * static_cast<int>(spec_.bodies.size());
  reference_.resize(n);
  for (size_t b = 0; b < spec_.beams.size(); ++b) {
    for (int node = 0; node <= spec_.beams[b].elements; ++node) {
      const int v = RawIndex(b, node, 0);
      reference_.segment<2>(v) = meshes_[b].position[node];
      reference_.segment<2>(v + 2) = meshes_[b].tangent[node];
    }
  }
  for (size_t b = 0; b < spec_.bodies.size(); ++b) {
    const int v = BodyRawIndex(static_cast<int>(b), 0);
    reference_.segment<2>(v) = spec_.bodies[b].position;
    reference_(v + 2) = spec_.bodies[b].angle;
  }
}

void Model::Eliminate(const std::vector<LinearConstraint>& constraints) {
  const int n = static_cast<int>(reference_.size());
  Eliminator eliminator(n, constraints);
  for (size_t k = 0; k < constraints.size(); ++k) eliminator.Apply(static_cast<int>(k), length_scale_);
  std::vector<int> dof_of(n, -1);
  for (int v = 0; v < n; ++v) {
    if (eliminator.free(v)) {
      dof_of[v] = num_dofs_++;
      dof_raw_.push_back(v);
    }
  }
  raw_.resize(n);
  for (int v = 0; v < n; ++v) {
    const Linear& e = eliminator.expr(v);
    CoordinateMap& map = raw_[v];
    for (const auto& [f, coef] : e.terms) map.terms.emplace_back(dof_of[f], coef);
    map.offset = e.c0;
    map.offset_rate = e.c1;
  }
}

void Model::MakeElements() {
  for (size_t b = 0; b < spec_.beams.size(); ++b) {
    const BeamSpec& beam = spec_.beams[b];
    const bool straight = beam.shape == BeamSpec::Shape::kStraight;  // then its elements are alike
    const BeamElement first = BeamElement::Create(ElementOf(beam, meshes_[b], 0), beam.path);
    for (int k = 0; k < beam.elements; ++k) {
      std::vector<int> raw;
      for (int c = 0; c < 8; ++c) raw.push_back(RawIndex(b, k + c / 4, c % 4));
      elements_.push_back({static_cast<int>(b),
                           straight || k == 0 ? first : BeamElement::Create(ElementOf(beam, meshes_[b], k), beam.path),
                           MakeGather(raw)});
    }
  }
}

// Nodal loads keep their node's gather; distributed loads and gravity become constant
// consistent vectors, one per load (for time functions) and their sum.
void Model::MakeLoads() {
  const int n = num_raw();
  for (size_t index = 0; index < spec_.loads.size(); ++index) {
    const LoadSpec& load = spec_.loads[index];
    if (load.type == LoadSpec::Type::kForce || load.type == LoadSpec::Type::kMoment ||
        load.type == LoadSpec::Type::kFollower) {
      const int v = RawIndex(load.node, 0);
      nodal_loads_.push_back({load.type, static_cast<int>(index), v, load.value, load.moment,
                              MakeGather({v, v + 1, v + 2, v + 3}), load.path});
      continue;
    }
    Eigen::VectorXd Q_load = Eigen::VectorXd::Zero(n);
    for (const ModelElement& e : elements_) {
      if (load.type == LoadSpec::Type::kDistributed && e.beam != load.beam) continue;
      const Eigen::Vector2d q = load.type == LoadSpec::Type::kGravity
                                    ? Eigen::Vector2d(e.element.parameters().rhoA * load.value)
                                    : load.value;
      const Vector8 Q = e.element.DistributedLoad(q);
      for (int c = 0; c < 8; ++c) Q_load(e.gather.raw[c]) += Q(c);
    }
    if (load.type == LoadSpec::Type::kGravity) {
      for (size_t b = 0; b < spec_.bodies.size(); ++b) {
        Q_load.segment<2>(BodyRawIndex(static_cast<int>(b), 0)) += spec_.bodies[b].mass * load.value;
      }
    }
    if (distributed_load_.size() == 0) distributed_load_ = Eigen::VectorXd::Zero(n);
    distributed_load_ += Q_load;
    distributed_loads_.push_back({static_cast<int>(index), std::move(Q_load)});
  }
}

Gather Model::MakeGather(const std::vector<int>& raw) const {
  Gather g;
  g.raw = raw;
  std::set<int> dofs;
  for (int v : raw) {
    for (const auto& term : raw_[v].terms) dofs.insert(term.first);
  }
  g.dofs.assign(dofs.begin(), dofs.end());
  const int rows = static_cast<int>(raw.size()), cols = static_cast<int>(g.dofs.size());
  g.T = Eigen::MatrixXd::Zero(rows, cols);
  g.offset.resize(rows);
  g.offset_rate.resize(rows);
  for (int i = 0; i < rows; ++i) {
    const CoordinateMap& map = raw_[raw[i]];
    for (const auto& [dof, coef] : map.terms) {
      const int j = static_cast<int>(std::lower_bound(g.dofs.begin(), g.dofs.end(), dof) - g.dofs.begin());
      g.T(i, j) = coef;
    }
    g.offset(i) = map.offset;
    g.offset_rate(i) = map.offset_rate;
  }
  return g;
}

Eigen::VectorXd Model::StepScale() const {
  Eigen::VectorXd scale(num_dofs_);
  for (int d = 0; d < num_dofs_; ++d) {
    const RawKind kind = Kind(dof_raw_[d]);
    scale(d) = kind == RawKind::kPosition || kind == RawKind::kBodyPosition ? length_scale_ : 1.0;
  }
  return scale;
}

RawKind Model::Kind(int v) const {
  if (v >= body_offset_) return (v - body_offset_) % 3 < 2 ? RawKind::kBodyPosition : RawKind::kBodyAngle;
  const int b =
      static_cast<int>(std::upper_bound(beam_offset_.begin(), beam_offset_.end(), v) - beam_offset_.begin()) - 1;
  return (v - beam_offset_[b]) % 4 < 2 ? RawKind::kPosition : RawKind::kSlope;
}

std::string Model::FirstFollowerLoad() const {
  for (const NodalLoad& load : nodal_loads_) {
    if (load.type == LoadSpec::Type::kFollower) return load.path;
  }
  return "";
}

std::string Model::MembraneLockingWarning() const {
  size_t first = 0;  // the beam's first element: its rule, resolved from the default
  for (const BeamSpec& beam : spec_.beams) {
    const ElementParameters& p = elements_[first].element.parameters();
    first += beam.elements;
    if (p.quadrature.rfind("gauss", 0) != 0 || !(p.EI > 0)) continue;
    const bool curved = beam.shape != BeamSpec::Shape::kStraight;
    const double slenderness = p.EA * beam.length * beam.length / p.EI;
    if (slenderness < (curved ? 1e3 : 1e5)) continue;
    char ratio[32];
    std::snprintf(ratio, sizeof ratio, "%.0e", slenderness);
    return beam.path + " (" + Quote(beam.name) + "): " + p.quadrature + " on a " + (curved ? "curved" : "slender") +
           " beam (EA L^2/EI = " + ratio +
           ") locks: its answer converges only at second order in the mesh; quadrature \"lobatto_3_3\" does not "
           "lock (docs/locking-study.md)";
  }
  return "";
}

double Model::mass() const {
  double mass = 0;
  for (const BeamSpec& beam : spec_.beams) mass += beam.section.rhoA * beam.length;
  for (const BodySpec& body : spec_.bodies) mass += body.mass;
  return mass;
}

void Model::RequireStatic() const {
  if (!spec_.bodies.empty()) throw InputError(spec_.bodies.front().path, "rigid bodies need a dynamic analysis");
  if (!spec_.point_joints.empty()) {
    throw InputError(spec_.point_joints.front().path, "joints with points (multipliers) need a dynamic analysis");
  }
  if (!spec_.drives.empty()) throw InputError(spec_.drives.front().path, "drives need a dynamic analysis");
  for (const LoadSpec& load : spec_.loads) {
    if (load.function) throw InputError(load.path + ".time_function", "only a dynamic analysis takes time functions");
  }
}

Eigen::VectorXd Model::ReferenceDofs() const {
  Eigen::VectorXd q(num_dofs_);
  for (int d = 0; d < num_dofs_; ++d) q(d) = reference_(dof_raw_[d]);
  return q;
}

Eigen::VectorXd Model::Expand(const Eigen::VectorXd& q, double lambda) const {
  Eigen::VectorXd x(num_raw());
  for (int v = 0; v < num_raw(); ++v) {
    const CoordinateMap& map = raw_[v];
    double value = map.offset + lambda * map.offset_rate;
    for (const auto& [dof, coef] : map.terms) value += coef * q(dof);
    x(v) = value;
  }
  return x;
}

Eigen::VectorXd Model::ExpandVelocity(const Eigen::VectorXd& v) const {
  Eigen::VectorXd x_dot(num_raw());
  for (int r = 0; r < num_raw(); ++r) {
    double value = 0;
    for (const auto& [dof, coef] : raw_[r].terms) value += coef * v(dof);
    x_dot(r) = value;
  }
  return x_dot;
}

std::string Model::DescribeRaw(int v) const {
  if (v >= body_offset_) {
    constexpr const char* kNames[3] = {"x", "y", "angle"};
    return "body \"" + spec_.bodies[(v - body_offset_) / 3].name + "\" " + kNames[(v - body_offset_) % 3];
  }
  const int b =
      static_cast<int>(std::upper_bound(beam_offset_.begin(), beam_offset_.end(), v) - beam_offset_.begin()) - 1;
  std::ostringstream out;
  out << "beam \"" << spec_.beams[b].name << "\" node " << (v - beam_offset_[b]) / 4 << " "
      << kCoordinateNames[(v - beam_offset_[b]) % 4];
  return out.str();
}

}  // namespace ancf
