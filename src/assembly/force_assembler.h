#pragma once

// Equilibrium of a Model in its free coordinates q at load factor lambda:
//
//     R(q, lambda) = T^T ( f_int(x) - lambda Q(x) ),    K = dR/dq,    x = x(q, lambda),
//
// with f_int = dU/dx assembled from the generated element kernels and Q the loads. Each
// element kernel runs once per evaluation. The sparsity pattern of K is fixed at
// construction, and every kernel output has a precomputed slot in it, so assembly is a
// scatter with no search (and no allocation, except for coordinates that a rotated clamp or
// an angled rigid joint writes as combinations of several dofs).

#include <vector>

#include <Eigen/Core>

#include <ancf/element/kernel_isa.h>
#include <ancf/model/model.h>

#include "linalg/sparse_matrix.h"

namespace ancf {

// The load pattern in the free coordinates, T^T Q(x(q, lambda)) = -dR/dlambda for a model with
// no driven coordinate: what arc-length continuation scales (followers turn with x).
Eigen::VectorXd LoadVector(const Model& model, const Eigen::VectorXd& q, double lambda);

struct BatchKernelSet;

class ForceAssembler {
 public:
  // The element kernels run in batches on `isa` (ancf/element/kernel_isa.h); every path gives
  // the same bits. @pre KernelIsaSupported(isa).
  explicit ForceAssembler(const Model& model, KernelIsa isa = DefaultKernelIsa());

  const Model& model() const { return model_; }
  int num_dofs() const { return model_.num_dofs(); }
  // True when no load makes K unsymmetric (follower forces do).
  bool symmetric() const { return symmetric_; }

  // R and, unless tangent is null, K (with the pattern of pattern()). Returns the force
  // scale: the largest entry of any element's internal force or of lambda Q, the size
  // against which R's round-off is judged. `load_factors`, when given, scales each load
  // (indexed as Model::loads()) on top of lambda: the loads' time functions. @pre residual != nullptr.
  double Evaluate(const Eigen::VectorXd& q, double lambda, Eigen::VectorXd* residual, SparseMatrix* tangent,
                  const std::vector<double>* load_factors = nullptr) const;

  // Evaluate with the internal force replaced by the discrete gradient of the strain energy
  // between x(q0, lambda) and x(q1, lambda) (assembly/discrete_gradient.h; docs/dynamics.md,
  // "Discrete gradient (energy-momentum)"), the residual of energy-momentum schemes:
  //     R(q0, q1) = T^T sum_e gradU_e(x0_e, x1_e) - lambda Q(x(q_mid, lambda)),  q_mid = (q0 + q1) / 2,
  // so that R . (q1 - q0) = U(q1) - U(q0) - lambda Q . (q1 - q0) with the loads at the
  // midpoint. Unless null, `tangent` gets K(q_mid) = dR/dq of Evaluate at q_mid; the
  // derivative of the correction term is left out. Returns the force scale, scatter and
  // `load_factors` as Evaluate. @pre residual != nullptr.
  double DiscreteGradient(const Eigen::VectorXd& q0, const Eigen::VectorXd& q1, double lambda,
                          Eigen::VectorXd* residual, SparseMatrix* tangent,
                          const std::vector<double>* load_factors = nullptr) const;

  // f_int - lambda Q in raw coordinates: at a supported or driven coordinate, the reaction
  // that the constraint exerts on the node it names.
  Eigen::VectorXd RawResidual(const Eigen::VectorXd& q, double lambda) const;

  // Displacement control: the force the driven constraint applies, conjugate to the driven
  // coordinate (the load that would hold it there). It sums the raw residual over every raw
  // coordinate the drive moves, so a node shared through a joint counts all its beams.
  // @pre the model has a driven coordinate.
  double DrivenReaction(const Eigen::VectorXd& q, double lambda) const;

  // Elastic strain energy U(x(q, lambda)).
  double StrainEnergy(const Eigen::VectorXd& q, double lambda) const;

  // Work of the conservative loads at load factor 1 between raw states x_from and x_to:
  // forces through the displacement, moments through the slopes' turn (each slope must turn
  // less than pi between the two; sum over small steps for larger turns). @pre symmetric().
  // `load_factors` as in Evaluate.
  double LoadWork(const Eigen::VectorXd& x_from, const Eigen::VectorXd& x_to,
                  const std::vector<double>* load_factors = nullptr) const;

  // Total potential U - lambda W of a conservative scene, up to a constant, W measured from
  // x_start (LoadWork). R is its gradient in q.
  double TotalPotential(const Eigen::VectorXd& q, double lambda, const Eigen::VectorXd& x_start) const;

  // Kelvin-Voigt strain-rate damping (dynamics): adds eta J^T J e' per element to `residual`
  // and, unless null, eta J^T J to `damping` (pattern()), J the element's strain-residual
  // Jacobian at x(q, 1) and e' its nodal velocities. A rigid motion leaves the strain
  // residuals unchanged (J e' = 0), so it is not damped.
  void AddStrainRateDamping(const Eigen::VectorXd& q, const Eigen::VectorXd& v, double eta, Eigen::VectorXd* residual,
                            SparseMatrix* damping) const;

  const SparseMatrix& pattern() const { return pattern_; }
  KernelIsa kernel_isa() const;

 private:
  struct Slots {
    std::vector<int> value_index;  // dofs.size()^2, column-major: slot of (dofs[i], dofs[j])
    std::vector<int> local;        // per raw row: local dof index if T is a 0/1 selection, else -1
    bool selection = true;         // every row of T has at most one entry, equal to 1
  };
  Slots MakeSlots(const Gather& g) const;
  void MakeBatches();
  template <int N>
  static Eigen::Matrix<double, N, 1> Local(const Gather& g, const Slots& slots, const Eigen::VectorXd& q,
                                           double lambda);
  // R (of size num_dofs()) set to zero and, unless tangent is null, K to the pattern with
  // zero values, whose value array is returned (else null).
  double* ResetOutputs(Eigen::VectorXd* residual, SparseMatrix* tangent) const;
  // Adds a local force g (and, unless either is null, stiffness k) on a gather's rows into R
  // (and K's values).
  template <int N>
  static void Scatter(const Gather& gather, const Slots& slots, const Eigen::Matrix<double, N, 1>& g,
                      const Eigen::Matrix<double, N, N>* k, Eigen::VectorXd* residual, double* values);
  // Runs kernel(b, out) for every batch b, which writes its elements' outputs into out in the
  // layout of a batched kernel (an energy and gradient, and a Hessian unless values is null:
  // `outputs` entries of width lanes), and adds them into R (and K's values, unless null),
  // threaded as described below. Returns the largest force entry.
  template <typename Kernel>
  double AssembleElements(const Kernel& kernel, int outputs, Eigen::VectorXd* residual, double* values) const;
  // Adds -lambda Q(x(q, lambda)) and its tangent; returns the largest load entry.
  double AddLoads(const Eigen::VectorXd& q, double lambda, const std::vector<double>* load_factors,
                  Eigen::VectorXd* residual, double* values) const;
  // Adds lane j of a batch output into R (and K's values, unless null); returns its largest
  // force entry.
  double AddElement(size_t n, const double* out, int j, Eigen::VectorXd* residual, double* values) const;
  // Nodal vectors x(q, lambda) of batch b's elements into e (8 entries of width lanes); lanes
  // past its last element repeat that element.
  void GatherBatch(size_t b, const Eigen::VectorXd& q, double lambda, double* e) const;
  // Runs batched kernel `variant` (as generated::KernelVariants) on batch b at x(q, lambda).
  void RunBatch(size_t b, int variant, const Eigen::VectorXd& q, double lambda, double* out) const;

  // Elements in batches of up to width() consecutive ones with the same kernels, one element
  // per lane; inputs: their generated::KernelInput fields, kBatchInputs entries of width lanes.
  struct Batch {
    size_t first;
    int count;
    int formulation;  // index in generated::kFormulationKernels
    int curved;
    std::vector<double> inputs;
  };
  int width() const;
  const BatchKernelSet* batch_kernels_;
  std::vector<Batch> batches_;

  // Where the kernel outputs of an element whose gather is a selection go: the entry of R
  // per row and the value slot of K per entry (column-major), -1 for a fixed coordinate. One
  // indirection per entry: the serial scatter is what limits the threaded assembly.
  struct ElementTargets {
    int row[8];
    int slot[64];
    bool all_free;   // no -1 above (an element clear of supports): the scatter needs no tests
    bool selection;  // Slots::selection, kept here so that gather and scatter read one record
  };
  std::vector<ElementTargets> element_targets_;

  // Element assembly on several threads (OpenMP, opt-in with OMP_NUM_THREADS, from
  // kParallelElements elements on): the batches are cut into kBlocks blocks; the kernels of a
  // block run in parallel into element_buffer_, and the scatter of each block into R and K
  // runs on one thread in element order, overlapped with the kernels of the next block (two
  // blocks in the buffer). Every entry of R and K is thus summed in the same order for any
  // thread count: the results are bit-identical. A fixed number of blocks keeps the barriers
  // few (each one costs a time slice when another process holds a core). The buffer is sized
  // here, so Evaluate allocates nothing, and makes Evaluate unsafe to call concurrently on
  // one ForceAssembler.
  static constexpr size_t kBlocks = 8;
  size_t block_batches_ = 0;
  mutable std::vector<double> element_buffer_;  // 2 * block_batches_ batch outputs

  // A distributed load vector in the free coordinates, T^T Q, and its largest raw entry.
  struct FreeLoad {
    Eigen::VectorXd free;
    double largest;
  };
  std::vector<FreeLoad> distributed_free_;  // Model::distributed_load(), then distributed_loads()

  const Model& model_;
  SparseMatrix pattern_;
  std::vector<Slots> element_slots_;
  std::vector<Slots> load_slots_;
  bool symmetric_ = true;
};

}  // namespace ancf
