#include "assembly/force_assembler.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#ifdef _OPENMP
#include <omp.h>
#endif

#include <ancf/input_error.h>

#include "assembly/discrete_gradient.h"
#include "common/check.h"
#include "common/kernel_counters.h"
#include "element/batch_inputs.h"
#include "element/batch_kernels.h"
#include "loads/nodal_loads.h"

namespace ancf {
namespace {

// Fewer elements than this are assembled on one thread: the start of the threads and the
// barriers (about 10 per assembly) would eat the gain (benchmarks/README.md).
constexpr size_t kParallelElements = 1000;

#ifdef _OPENMP
// Opt-in: OpenMP's thread count when OMP_NUM_THREADS is set, else one thread. On a machine
// whose cores other processes keep busy, each barrier waits a time slice for the thread that
// lost its core: measured up to 80 ms per assembly of 30 to 3000 elements, against at most
// 1.7 ms on one thread (benchmarks/README.md).
int AssemblyThreads() {
  return std::getenv("OMP_NUM_THREADS") != nullptr ? omp_get_max_threads() : 1;
}
#endif

}  // namespace

template <int N>
Eigen::Matrix<double, N, 1> ForceAssembler::Local(const Gather& g, const Slots& slots, const Eigen::VectorXd& q,
                                                  double lambda) {
  Eigen::Matrix<double, N, 1> x = g.offset + lambda * g.offset_rate;
  if (slots.selection) {
    for (int r = 0; r < N; ++r) {
      if (slots.local[r] >= 0) x(r) += q(g.dofs[slots.local[r]]);
    }
    return x;
  }
  for (int j = 0; j < static_cast<int>(g.dofs.size()); ++j) x += g.T.col(j) * q(g.dofs[j]);
  return x;
}

ForceAssembler::ForceAssembler(const Model& model, KernelIsa isa) : batch_kernels_(&BatchKernels(isa)), model_(model) {
  // The pattern, built column by column: every pair of dofs a gather couples, and the
  // diagonal. (Triplets and setFromTriplets took 4x the memory and, with the page faults
  // of that fresh memory, as long as a whole Newton solve of 512 elements.)
  std::vector<const Gather*> gathers;
  for (const ModelElement& e : model.elements()) gathers.push_back(&e.gather);
  for (const NodalLoad& load : model.nodal_loads()) {
    if (load.type != LoadSpec::Type::kForce) gathers.push_back(&load.gather);
    if (load.type == LoadSpec::Type::kFollower) symmetric_ = false;
  }
  const int n = model.num_dofs();
  std::vector<int> begin(n + 1, 0);
  for (const Gather* g : gathers) {
    for (int j : g->dofs) begin[j + 1] += static_cast<int>(g->dofs.size());
  }
  for (int d = 0; d < n; ++d) begin[d + 1] += 1 + begin[d];
  std::vector<int> rows(begin[n]), fill(begin.begin(), begin.end() - 1);
  for (const Gather* g : gathers) {
    for (int j : g->dofs) {
      for (int i : g->dofs) rows[fill[j]++] = i;
    }
  }
  for (int d = 0; d < n; ++d) rows[fill[d]++] = d;
  pattern_.resize(n, n);
  pattern_.resizeNonZeros(static_cast<Eigen::Index>(rows.size()));  // an upper bound, trimmed below
  int* outer = pattern_.outerIndexPtr();
  int* inner = pattern_.innerIndexPtr();
  int nonzeros = 0;
  outer[0] = 0;
  for (int j = 0; j < n; ++j) {
    std::sort(rows.begin() + begin[j], rows.begin() + begin[j + 1]);
    const auto last = std::unique(rows.begin() + begin[j], rows.begin() + begin[j + 1]);
    nonzeros = static_cast<int>(std::copy(rows.begin() + begin[j], last, inner + nonzeros) - inner);
    outer[j + 1] = nonzeros;
  }
  pattern_.resizeNonZeros(nonzeros);
  pattern_.data().squeeze();  // the upper bound's spare capacity, ~240 B per element
  pattern_.coeffs().setZero();
  element_slots_.reserve(model.elements().size());
  load_slots_.reserve(model.nodal_loads().size());
  for (const ModelElement& e : model.elements()) element_slots_.push_back(MakeSlots(e.gather));
  for (const NodalLoad& load : model.nodal_loads()) load_slots_.push_back(MakeSlots(load.gather));
  element_targets_.resize(model.elements().size());
  for (size_t e = 0; e < model.elements().size(); ++e) {
    const Slots& slots = element_slots_[e];
    if (!slots.selection) continue;
    const std::vector<int>& dofs = model.elements()[e].gather.dofs;
    const int m = static_cast<int>(dofs.size());
    ElementTargets& t = element_targets_[e];
    for (int c = 0; c < 8; ++c) {
      t.row[c] = slots.local[c] >= 0 ? dofs[slots.local[c]] : -1;
      for (int r = 0; r < 8; ++r) {
        const bool free = slots.local[r] >= 0 && slots.local[c] >= 0;
        t.slot[r + 8 * c] = free ? slots.value_index[slots.local[r] + m * slots.local[c]] : -1;
      }
    }
    t.all_free = std::all_of(t.slot, t.slot + 64, [](int slot) { return slot >= 0; });
    t.selection = true;
  }
  MakeBatches();
  // The distributed loads in the free coordinates, once: they do not depend on q.
  auto free_load = [&](const Eigen::VectorXd& raw) {
    FreeLoad load{Eigen::VectorXd::Zero(n), raw.size() > 0 ? raw.cwiseAbs().maxCoeff() : 0.0};
    for (int v = 0; v < raw.size(); ++v) {
      if (raw(v) == 0) continue;
      for (const auto& [dof, coef] : model.raw(v).terms) load.free(dof) += coef * raw(v);
    }
    return load;
  };
  distributed_free_.push_back(free_load(model.distributed_load()));
  for (const DistributedLoadVector& d : model.distributed_loads()) distributed_free_.push_back(free_load(d.value));
  if (model.elements().size() >= kParallelElements) {
    block_batches_ = (batches_.size() + kBlocks - 1) / kBlocks;
    element_buffer_.resize(2 * block_batches_ * kBatchMaxOutputs * width());
  }
}

void ForceAssembler::MakeBatches() {
  const std::vector<ModelElement>& elements = model_.elements();
  const int w = width();
  for (size_t n = 0; n < elements.size(); ++n) {
    const BeamElement& element = elements[n].element;
    const bool join = !batches_.empty() && batches_.back().count < w &&
                      batches_.back().formulation == element.kernel_index() &&
                      batches_.back().curved == static_cast<int>(element.curved());
    if (!join) batches_.push_back({n, 0, element.kernel_index(), element.curved(), {}});
    ++batches_.back().count;
  }
  for (Batch& batch : batches_) {
    batch.inputs.resize(kBatchInputs * w);
    for (int j = 0; j < w; ++j) {
      PackBatchInput(elements[batch.first + std::min(j, batch.count - 1)].element.kernel_input(), j, w,
                     batch.inputs.data());
    }
  }
}

int ForceAssembler::width() const {
  return batch_kernels_->width;
}

KernelIsa ForceAssembler::kernel_isa() const {
  return batch_kernels_->isa;
}

ForceAssembler::Slots ForceAssembler::MakeSlots(const Gather& g) const {
  Slots s;
  const int m = static_cast<int>(g.dofs.size());
  s.value_index.resize(m * m);
  // dofs and each column's rows are both ascending: one merge per column finds them all.
  for (int j = 0; j < m; ++j) {
    const int* found = pattern_.innerIndexPtr() + pattern_.outerIndexPtr()[g.dofs[j]];
    const int* end = pattern_.innerIndexPtr() + pattern_.outerIndexPtr()[g.dofs[j] + 1];
    for (int i = 0; i < m; ++i) {
      while (found != end && *found < g.dofs[i]) ++found;
      ANCF_CHECK(found != end && *found == g.dofs[i]);
      s.value_index[i + m * j] = static_cast<int>(found - pattern_.innerIndexPtr());
    }
  }
  s.local.assign(g.T.rows(), -1);
  for (int r = 0; r < g.T.rows(); ++r) {
    int nonzeros = 0;
    for (int c = 0; c < m; ++c) {
      if (g.T(r, c) == 0) continue;
      ++nonzeros;
      if (g.T(r, c) == 1) s.local[r] = c;
    }
    if (nonzeros > 1 || (nonzeros == 1 && s.local[r] < 0)) s.selection = false;
  }
  return s;
}

double* ForceAssembler::ResetOutputs(Eigen::VectorXd* residual, SparseMatrix* tangent) const {
  ANCF_CHECK(residual != nullptr);
  residual->setZero(num_dofs());
  if (tangent == nullptr) return nullptr;
  if (tangent->nonZeros() != pattern_.nonZeros()) *tangent = pattern_;
  double* values = tangent->valuePtr();
  std::fill(values, values + tangent->nonZeros(), 0.0);
  return values;
}

template <int N>
void ForceAssembler::Scatter(const Gather& gather, const Slots& slots, const Eigen::Matrix<double, N, 1>& g,
                             const Eigen::Matrix<double, N, N>* k, Eigen::VectorXd* residual, double* values) {
  const int m = static_cast<int>(gather.dofs.size());
  if (slots.selection) {
    for (int r = 0; r < N; ++r) {
      if (slots.local[r] >= 0) (*residual)(gather.dofs[slots.local[r]]) += g(r);
    }
    if (k == nullptr || values == nullptr) return;
    for (int c = 0; c < N; ++c) {
      const int lc = slots.local[c];
      if (lc < 0) continue;
      for (int r = 0; r < N; ++r) {
        const int lr = slots.local[r];
        if (lr >= 0) values[slots.value_index[lr + m * lc]] += (*k)(r, c);
      }
    }
    return;
  }
  const Eigen::VectorXd gq = gather.T.transpose() * g;
  for (int i = 0; i < m; ++i) (*residual)(gather.dofs[i]) += gq(i);
  if (k == nullptr || values == nullptr) return;
  const Eigen::MatrixXd kq = gather.T.transpose() * (*k) * gather.T;
  for (int j = 0; j < m; ++j) {
    for (int i = 0; i < m; ++i) values[slots.value_index[i + m * j]] += kq(i, j);
  }
}

double ForceAssembler::AddElement(size_t n, const double* out, int j, Eigen::VectorXd* residual, double* values) const {
  const int w = width();
  auto force = [&](int r) { return out[(1 + r) * w + j]; };
  auto stiffness = [&](int k) { return out[(9 + k) * w + j]; };  // column-major
  double force_scale = 0;
  for (int r = 0; r < 8; ++r) force_scale = std::max(force_scale, std::abs(force(r)));
  if (element_targets_[n].selection) {  // the order of the general scatter, one lookup less
    const ElementTargets& t = element_targets_[n];
    double* R = residual->data();
    if (t.all_free) {
      for (int r = 0; r < 8; ++r) R[t.row[r]] += force(r);
      if (values == nullptr) return force_scale;
      const double* k = out + 9 * w + j;
      for (int i = 0; i < 64; ++i) values[t.slot[i]] += k[i * w];
      return force_scale;
    }
    for (int r = 0; r < 8; ++r) {
      if (t.row[r] >= 0) R[t.row[r]] += force(r);
    }
    if (values != nullptr) {
      for (int k = 0; k < 64; ++k) {
        if (t.slot[k] >= 0) values[t.slot[k]] += stiffness(k);
      }
    }
    return force_scale;
  }
  Vector8 g;
  Matrix8 k;
  for (int r = 0; r < 8; ++r) g(r) = force(r);
  if (values != nullptr) {
    for (int i = 0; i < 64; ++i) k.data()[i] = stiffness(i);
  }
  Scatter<8>(model_.elements()[n].gather, element_slots_[n], g, values != nullptr ? &k : nullptr, residual, values);
  return force_scale;
}

void ForceAssembler::GatherBatch(size_t b, const Eigen::VectorXd& q, double lambda, double* e) const {
  const Batch& batch = batches_[b];
  const int w = width();
  const std::vector<ModelElement>& elements = model_.elements();
  for (int j = 0; j < w; ++j) {
    const size_t n = batch.first + std::min(j, batch.count - 1);
    const Gather& g = elements[n].gather;
    const ElementTargets& t = element_targets_[n];
    if (t.selection) {  // Local's sums, with the dofs from the scatter's record
      for (int k = 0; k < 8; ++k) {
        double x = g.offset(k) + lambda * g.offset_rate(k);
        if (t.row[k] >= 0) x += q(t.row[k]);
        e[k * w + j] = x;
      }
      continue;
    }
    const Vector8 x = Local<8>(g, element_slots_[n], q, lambda);
    for (int k = 0; k < 8; ++k) e[k * w + j] = x(k);
  }
}

void ForceAssembler::RunBatch(size_t b, int variant, const Eigen::VectorXd& q, double lambda, double* out) const {
  double e[8 * 8];
  GatherBatch(b, q, lambda, e);
  const Batch& batch = batches_[b];
  batch_kernels_->kernels[batch.formulation][batch.curved][variant](e, batch.inputs.data(), out);
}

template <typename Kernel>
double ForceAssembler::AssembleElements(const Kernel& kernel, [[maybe_unused]] int outputs, Eigen::VectorXd* residual,
                                        double* values) const {
  const size_t num_batches = batches_.size();
  double force_scale = 0;
  auto add = [&](size_t b, const double* out) {
    for (int j = 0; j < batches_[b].count; ++j) {
      force_scale = std::max(force_scale, AddElement(batches_[b].first + j, out, j, residual, values));
    }
  };
#ifdef _OPENMP
  if (!element_buffer_.empty() && AssemblyThreads() > 1) {  // getenv only where threads could run
    const size_t stride = static_cast<size_t>(outputs) * width();
    const size_t size = block_batches_;
    double* buffer = element_buffer_.data();
    auto slot = [&](size_t b) { return buffer + (b / size % 2 * size + b % size) * stride; };
#pragma omp parallel
    for (size_t block = 0; block <= kBlocks; ++block) {
      if (block > 0) {
        // One thread adds block - 1 while the others start on block (the other half of the
        // buffer); it joins them when done.
#pragma omp single nowait
        for (size_t b = (block - 1) * size; b < std::min(block * size, num_batches); ++b) add(b, slot(b));
      }
      if (block < kBlocks) {
#pragma omp for schedule(dynamic, 4)
        for (size_t b = block * size; b < std::min((block + 1) * size, num_batches); ++b) kernel(b, slot(b));
      }
    }
    return force_scale;
  }
#endif
  double out[kBatchMaxOutputs * 8];
  for (size_t b = 0; b < num_batches; ++b) {
    kernel(b, out);
    add(b, out);
  }
  return force_scale;
}

double ForceAssembler::AddLoads(const Eigen::VectorXd& q, double lambda, const std::vector<double>* load_factors,
                                Eigen::VectorXd* residual, double* values) const {
  double force_scale = 0;
  const std::vector<NodalLoad>& loads = model_.nodal_loads();
  for (size_t n = 0; n < loads.size(); ++n) {
    const NodalLoad& load = loads[n];
    const Eigen::Vector4d node = Local<4>(load.gather, load_slots_[n], q, lambda);
    Eigen::Vector4d Q;
    Eigen::Matrix4d Q_D_x;
    NodalLoadForce(load.type, load.value, load.moment, node, &Q, &Q_D_x);
    const double factor = lambda * (load_factors != nullptr ? (*load_factors)[load.load] : 1.0);
    const Eigen::Vector4d g = -factor * Q;
    const Eigen::Matrix4d k = -factor * Q_D_x;
    Scatter<4>(load.gather, load_slots_[n], g, load.type == LoadSpec::Type::kForce ? nullptr : &k, residual, values);
    force_scale = std::max(force_scale, g.cwiseAbs().maxCoeff());
  }

  auto add_distributed = [&](const FreeLoad& load, double factor) {
    residual->noalias() -= factor * load.free;
    force_scale = std::max(force_scale, std::abs(factor) * load.largest);
  };
  if (load_factors == nullptr) {
    if (model_.distributed_load().size() > 0) add_distributed(distributed_free_[0], lambda);
  } else {
    for (size_t d = 0; d < model_.distributed_loads().size(); ++d) {
      add_distributed(distributed_free_[1 + d], lambda * (*load_factors)[model_.distributed_loads()[d].load]);
    }
  }
  return force_scale;
}

double ForceAssembler::Evaluate(const Eigen::VectorXd& q, double lambda, Eigen::VectorXd* residual,
                                SparseMatrix* tangent, const std::vector<double>* load_factors) const {
  double* values = ResetOutputs(residual, tangent);
  const int variant = values != nullptr ? 2 : 1;  // energy, gradient (and Hessian)
  auto kernel = [&](size_t b, double* out) { RunBatch(b, variant, q, lambda, out); };
  const double element_scale = AssembleElements(kernel, values != nullptr ? 73 : 9, residual, values);
  kernel_counters::Add(values != nullptr ? kernel_counters::kHessian : kernel_counters::kGradient,
                       static_cast<long>(model_.elements().size()));
  return std::max(element_scale, AddLoads(q, lambda, load_factors, residual, values));
}

double ForceAssembler::DiscreteGradient(const Eigen::VectorXd& q0, const Eigen::VectorXd& q1, double lambda,
                                        Eigen::VectorXd* residual, SparseMatrix* tangent,
                                        const std::vector<double>* load_factors) const {
  double* values = ResetOutputs(residual, tangent);
  const std::vector<ModelElement>& elements = model_.elements();
  const int w = width();
  const int variant = values != nullptr ? 2 : 1;  // at the turned midpoint; energies at both ends
  auto lane = [w](const double* e, int j) {
    Vector8 x;
    for (int k = 0; k < 8; ++k) x(k) = e[k * w + j];
    return x;
  };
  auto kernel = [&](size_t b, double* out) {
    double e0[8 * 8], e1[8 * 8], turned[8 * 8], U0[8], U1[8];
    GatherBatch(b, q0, lambda, e0);
    GatherBatch(b, q1, lambda, e1);
    for (int j = 0; j < w; ++j) {
      const Vector8 m = TurnedMidpoint(lane(e0, j), lane(e1, j));
      for (int k = 0; k < 8; ++k) turned[k * w + j] = m(k);
    }
    const Batch& batch = batches_[b];
    const generated::BatchKernel* kernels = batch_kernels_->kernels[batch.formulation][batch.curved];
    kernels[variant](turned, batch.inputs.data(), out);
    kernels[0](e0, batch.inputs.data(), U0);
    kernels[0](e1, batch.inputs.data(), U1);
    for (int j = 0; j < batch.count; ++j) {
      Vector8 g = lane(out + w, j);
      CorrectDiscreteGradient(elements[batch.first + j].element, lane(e0, j), lane(e1, j), U0[j], U1[j], &g);
      for (int k = 0; k < 8; ++k) out[(1 + k) * w + j] = g(k);
    }
  };
  const double element_scale = AssembleElements(kernel, values != nullptr ? 73 : 9, residual, values);
  const long num_elements = static_cast<long>(elements.size());
  kernel_counters::Add(kernel_counters::kEnergy, 2 * num_elements);
  kernel_counters::Add(values != nullptr ? kernel_counters::kHessian : kernel_counters::kGradient, num_elements);
  const Eigen::VectorXd q_mid = 0.5 * (q0 + q1);
  return std::max(element_scale, AddLoads(q_mid, lambda, load_factors, residual, values));
}

Eigen::VectorXd ForceAssembler::RawResidual(const Eigen::VectorXd& q, double lambda) const {
  Eigen::VectorXd r = Eigen::VectorXd::Zero(model_.num_raw());
  const Eigen::VectorXd x = model_.Expand(q, lambda);
  for (const ModelElement& e : model_.elements()) {
    Vector8 xe, force;
    for (int c = 0; c < 8; ++c) xe(c) = x(e.gather.raw[c]);
    e.element.EnergyForce(xe, &force);
    for (int c = 0; c < 8; ++c) r(e.gather.raw[c]) += force(c);
  }
  kernel_counters::Add(kernel_counters::kGradient, static_cast<long>(model_.elements().size()));
  for (const NodalLoad& load : model_.nodal_loads()) {
    Eigen::Vector4d Q;
    Eigen::Matrix4d unused;
    NodalLoadForce(load.type, load.value, load.moment, x.segment<4>(load.node_raw), &Q, &unused);
    r.segment<4>(load.node_raw) -= lambda * Q;
  }
  if (model_.distributed_load().size() > 0) r -= lambda * model_.distributed_load();
  return r;
}

Eigen::VectorXd LoadVector(const Model& model, const Eigen::VectorXd& q, double lambda) {
  const Eigen::VectorXd x = model.Expand(q, lambda);
  Eigen::VectorXd raw =
      model.distributed_load().size() > 0 ? model.distributed_load() : Eigen::VectorXd::Zero(model.num_raw());
  for (const NodalLoad& load : model.nodal_loads()) {
    Eigen::Vector4d Q;
    Eigen::Matrix4d unused;
    NodalLoadForce(load.type, load.value, load.moment, x.segment<4>(load.node_raw), &Q, &unused);
    raw.segment<4>(load.node_raw) += Q;
  }
  Eigen::VectorXd Q = Eigen::VectorXd::Zero(model.num_dofs());
  for (int v = 0; v < model.num_raw(); ++v) {
    if (raw(v) == 0) continue;
    for (const auto& [dof, coef] : model.raw(v).terms) Q(dof) += coef * raw(v);
  }
  return Q;
}

double ForceAssembler::DrivenReaction(const Eigen::VectorXd& q, double lambda) const {
  ANCF_CHECK(model_.driven());
  const int driven = model_.RawIndex(model_.driven()->node, model_.driven()->coordinate);
  const double travel = model_.raw(driven).offset_rate;  // target - reference, nonzero
  const Eigen::VectorXd r = RawResidual(q, lambda);
  double reaction = 0;
  for (int v = 0; v < model_.num_raw(); ++v) reaction += r(v) * model_.raw(v).offset_rate / travel;
  return reaction;
}

double ForceAssembler::StrainEnergy(const Eigen::VectorXd& q, double lambda) const {
  double U = 0;
  double out[8];
  for (size_t b = 0; b < batches_.size(); ++b) {
    RunBatch(b, 0, q, lambda, out);
    for (int j = 0; j < batches_[b].count; ++j) U += out[j];  // in element order, as one at a time
  }
  kernel_counters::Add(kernel_counters::kEnergy, static_cast<long>(model_.elements().size()));
  return U;
}

double ForceAssembler::LoadWork(const Eigen::VectorXd& x_from, const Eigen::VectorXd& x_to,
                                const std::vector<double>* load_factors) const {
  ANCF_CHECK(symmetric_);
  auto factor = [&](int load) { return load_factors != nullptr ? (*load_factors)[load] : 1.0; };
  double work = 0;
  for (const NodalLoad& load : model_.nodal_loads()) {
    const int v = load.node_raw;
    if (load.type == LoadSpec::Type::kForce) {
      work += factor(load.load) * load.value.dot(x_to.segment<2>(v) - x_from.segment<2>(v));
    } else {
      work += factor(load.load) * load.moment * TurnAngle(x_from.segment<2>(v + 2), x_to.segment<2>(v + 2));
    }
  }
  if (load_factors == nullptr) {
    if (model_.distributed_load().size() > 0) work += model_.distributed_load().dot(x_to - x_from);
  } else {
    for (const DistributedLoadVector& d : model_.distributed_loads())
      work += factor(d.load) * d.value.dot(x_to - x_from);
  }
  return work;
}

double ForceAssembler::TotalPotential(const Eigen::VectorXd& q, double lambda, const Eigen::VectorXd& x_start) const {
  return StrainEnergy(q, lambda) - lambda * LoadWork(x_start, model_.Expand(q, lambda));
}

void ForceAssembler::AddStrainRateDamping(const Eigen::VectorXd& q, const Eigen::VectorXd& v, double eta,
                                          Eigen::VectorXd* residual, SparseMatrix* damping) const {
  const std::vector<ModelElement>& elements = model_.elements();
  const int w = width();
  double out[kBatchMaxOutputs * 8];
  for (size_t b = 0; b < batches_.size(); ++b) {
    RunBatch(b, 4, q, 1.0, out);  // r, dr/de
    for (int lane = 0; lane < batches_[b].count; ++lane) {
      const size_t n = batches_[b].first + lane;
      const ModelElement& e = elements[n];
      const Gather& g = e.gather;
      const int m = static_cast<int>(g.dofs.size());
      Eigen::VectorXd v_local(m);
      for (int j = 0; j < m; ++j) v_local(j) = v(g.dofs[j]);
      const Vector8 x_dot = g.T * v_local;
      const int rows = e.element.num_strain_residuals();
      Eigen::Matrix<double, Eigen::Dynamic, 8, Eigen::RowMajor, generated::kMaxStrainResiduals, 8> J(rows, 8);
      for (int k = 0; k < 8 * rows; ++k) J.data()[k] = out[(rows + k) * w + lane];
      const Eigen::VectorXd force = g.T.transpose() * (eta * (J.transpose() * (J * x_dot)));
      for (int i = 0; i < m; ++i) (*residual)(g.dofs[i]) += force(i);
      if (damping == nullptr) continue;
      const Eigen::MatrixXd C = g.T.transpose() * (eta * J.transpose() * J) * g.T;
      const Slots& slots = element_slots_[n];
      for (int j = 0; j < m; ++j) {
        for (int i = 0; i < m; ++i) damping->valuePtr()[slots.value_index[i + m * j]] += C(i, j);
      }
    }
  }
  kernel_counters::Add(kernel_counters::kStrainResiduals, static_cast<long>(elements.size()));
  kernel_counters::Add(kernel_counters::kDamping, 1);
}

}  // namespace ancf
