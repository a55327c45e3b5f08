// Batched element kernels (src/element/batch_kernels.h, docs/kernels.md "Batched kernels"):
// every path (scalar, SSE2, AVX2, AVX-512, as this CPU supports) performs the scalar kernels'
// IEEE operations lane by lane, with no fused multiply-adds, so the bound stated and tested
// here is equality to the bit: per kernel against the scalar kernels of the registry, and for
// the assembled R, K, U and force scale against the scalar path. Each path is deterministic:
// evaluating again gives the same bits.

#include "element/batch_kernels.h"

#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <ancf/element/kernel_isa.h>
#include <ancf/input_error.h>
#include <ancf/model/model.h>

#include "assembly/force_assembler.h"
#include "static_test_scenes.h"
#include "test_support.h"

namespace ancf {
namespace {

using testing::BuildModel;

constexpr KernelIsa kIsas[] = {KernelIsa::kScalar, KernelIsa::kSse2, KernelIsa::kAvx2, KernelIsa::kAvx512};

bool SameBits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

bool SameBits(const double* a, const double* b, long n) {
  return std::memcmp(a, b, sizeof(double) * static_cast<size_t>(n)) == 0;
}

std::vector<KernelIsa> SupportedIsas() {
  std::vector<KernelIsa> out;
  for (KernelIsa isa : kIsas) {
    if (KernelIsaSupported(isa)) out.push_back(isa);
  }
  return out;
}

// One element of a batch: its state and constants, different in every lane.
struct Lane {
  Vector8 e;
  generated::KernelInput in;
};

Lane RandomLane(std::mt19937& rng, const generated::FormulationKernels& f, bool curved) {
  std::uniform_real_distribution<double> unit(0.5, 2.0);
  Lane lane;
  lane.in.l = 0.3 * unit(rng);
  lane.in.EA = 1e6 * unit(rng);
  lane.in.EI = 10 * unit(rng);
  if (curved) {
    const Vector8 e0 = testing::RandomDeformedState(rng, lane.in.l, 0.1);
    f.strains(e0, lane.in, lane.in.reference_strains);
  } else if (f.uses_reference_strain) {
    lane.in.eps0 = 0.01 * unit(rng);
    lane.in.kappa0 = 0.5 * unit(rng);
  }
  lane.e = testing::RandomDeformedState(rng, lane.in.l, 0.2);
  return lane;
}

// What the scalar kernel of `variant` gives, in the batched kernels' output layout.
std::vector<double> ScalarOutputs(const generated::KernelVariants& v, int variant, int n, const Lane& lane) {
  Vector8 g;
  Matrix8 h;
  std::vector<double> out;
  switch (variant) {
    case 0: return {v.energy(lane.e, lane.in)};
    case 1:
      out = {v.energy_gradient(lane.e, lane.in, &g)};
      out.insert(out.end(), g.data(), g.data() + 8);
      return out;
    case 2:
      out = {v.energy_gradient_hessian(lane.e, lane.in, &g, &h)};
      out.insert(out.end(), g.data(), g.data() + 8);
      out.insert(out.end(), h.data(), h.data() + 64);
      return out;
    case 3:
      out.resize(n);
      v.strain_residuals(lane.e, lane.in, out.data());
      return out;
    default:
      out.resize(9 * n);
      v.strain_residuals_jacobian(lane.e, lane.in, out.data(), out.data() + n);
      return out;
  }
}

TEST(BatchKernels, EveryKernelOnEveryPathEqualsTheScalarKernelToTheBit) {
  ASSERT_EQ(generated::kNumFormulationKernels, 6);  // the batched table's first dimension
  int compared = 0;
  for (KernelIsa isa : SupportedIsas()) {
    const BatchKernelSet& set = BatchKernels(isa);
    const int w = set.width;
    ASSERT_EQ(w, KernelIsaWidth(isa));
    for (int f = 0; f < generated::kNumFormulationKernels; ++f) {
      const generated::FormulationKernels& kernels = generated::kFormulationKernels[f];
      const int n = kernels.num_strain_residuals;
      for (int curved = 0; curved < 2; ++curved) {
        std::mt19937 rng(100 * f + curved);
        std::vector<Lane> lanes;
        std::vector<double> e(8 * w), in(kBatchInputs * w);
        for (int j = 0; j < w; ++j) {
          lanes.push_back(RandomLane(rng, kernels, curved));
          const generated::KernelInput& c = lanes[j].in;
          const double fields[5] = {c.l, c.EA, c.EI, c.eps0, c.kappa0};
          for (int k = 0; k < 8; ++k) e[k * w + j] = lanes[j].e(k);
          for (int k = 0; k < kBatchInputs; ++k) in[k * w + j] = k < 5 ? fields[k] : c.reference_strains[k - 5];
        }
        const generated::KernelVariants& variants = curved ? kernels.curved : kernels.straight;
        for (int variant = 0; variant < 5; ++variant) {
          std::vector<double> out(kBatchMaxOutputs * w, 0.0);
          set.kernels[f][curved][variant](e.data(), in.data(), out.data());
          for (int j = 0; j < w; ++j) {
            const std::vector<double> expected = ScalarOutputs(variants, variant, n, lanes[j]);
            for (size_t k = 0; k < expected.size(); ++k) {
              ASSERT_TRUE(SameBits(out[k * w + j], expected[k]))
                  << KernelIsaName(isa) << " " << kernels.formulation << " " << kernels.rule << " curved " << curved
                  << " variant " << variant << " lane " << j << " output " << k << ": " << out[k * w + j]
                  << " != " << expected[k];
            }
            ++compared;
          }
        }
      }
    }
  }
  EXPECT_GE(compared, 6 * 2 * 5);  // the scalar path at least
}

// A cantilever of 37 elements (tail batches on every path) along (0.6, 0.8), so its clamp
// writes the first slope as a combination of dofs (the scatter's general path), and a
// quarter circle (curved kernels) of 11; every dof moved off the reference.
std::vector<testing::TestScene> Scenes(const std::string& formulation, const std::string& rule) {
  testing::TestScene straight = testing::S1(formulation, 37, 3.0, 1);
  straight.beams[0].direction = Eigen::Vector2d(0.6, 0.8);
  straight.beams[0].section.quadrature = rule;
  testing::TestScene arc = testing::S1(formulation, 11, 3.0, 1);
  arc.beams[0].shape = BeamSpec::Shape::kArc;
  arc.beams[0].length = 0;
  arc.beams[0].radius = 0.7;
  arc.beams[0].angle = M_PI / 2;
  arc.beams[0].section.quadrature = rule;
  return {straight, arc};
}

TEST(BatchKernels, AssemblyOnEveryPathEqualsTheScalarPathToTheBitAndRepeats) {
  const std::vector<KernelIsa> isas = SupportedIsas();
  for (const auto& [formulation, rule] : AvailableFormulations()) {
    for (const testing::TestScene& scene : Scenes(formulation, rule)) {
      const Model model = BuildModel(scene);
      std::mt19937 rng(3);
      std::uniform_real_distribution<double> unit(-1.0, 1.0);
      Eigen::VectorXd q = model.ReferenceDofs();
      for (int d = 0; d < q.size(); ++d) q(d) += 0.05 * unit(rng);
      const ForceAssembler scalar(model, KernelIsa::kScalar);
      Eigen::VectorXd R0, G0;
      SparseMatrix K0;
      const double scale0 = scalar.Evaluate(q, 0.7, &R0, &K0);
      scalar.Evaluate(q, 0.7, &G0, nullptr);
      const double U0 = scalar.StrainEnergy(q, 0.7);
      // The energy-momentum residual (its kernels at both ends and the turned midpoint) and
      // the strain-rate damping (the strain residuals' Jacobian).
      Eigen::VectorXd q1 = q, v = q;
      for (int d = 0; d < q.size(); ++d) {
        q1(d) += 0.01 * unit(rng);
        v(d) = unit(rng);
      }
      Eigen::VectorXd D0, C0_force = Eigen::VectorXd::Zero(q.size());
      SparseMatrix DK0, C0 = scalar.pattern();
      scalar.DiscreteGradient(q, q1, 0.7, &D0, &DK0);
      scalar.AddStrainRateDamping(q, v, 0.3, &C0_force, &C0);
      for (KernelIsa isa : isas) {
        const ForceAssembler vector(model, isa);
        ASSERT_EQ(vector.kernel_isa(), isa);
        for (int repeat = 0; repeat < 2; ++repeat) {
          Eigen::VectorXd R, G;
          SparseMatrix K;
          const double scale = vector.Evaluate(q, 0.7, &R, &K);
          vector.Evaluate(q, 0.7, &G, nullptr);
          const std::string what = std::string(KernelIsaName(isa)) + " " + formulation + " " + rule + " " +
                                   (scene.beams[0].shape == BeamSpec::Shape::kArc ? "arc" : "straight");
          ASSERT_EQ(K.nonZeros(), K0.nonZeros());
          EXPECT_TRUE(SameBits(R.data(), R0.data(), R.size())) << what;
          EXPECT_TRUE(SameBits(G.data(), G0.data(), G.size())) << what;
          EXPECT_TRUE(SameBits(K.valuePtr(), K0.valuePtr(), K.nonZeros())) << what;
          EXPECT_TRUE(SameBits(scale, scale0)) << what;
          EXPECT_TRUE(SameBits(vector.StrainEnergy(q, 0.7), U0)) << what;
          Eigen::VectorXd D, C_force = Eigen::VectorXd::Zero(q.size());
          SparseMatrix DK, C = vector.pattern();
          vector.DiscreteGradient(q, q1, 0.7, &D, &DK);
          vector.AddStrainRateDamping(q, v, 0.3, &C_force, &C);
          EXPECT_TRUE(SameBits(D.data(), D0.data(), D.size())) << what;
          EXPECT_TRUE(SameBits(DK.valuePtr(), DK0.valuePtr(), DK.nonZeros())) << what;
          EXPECT_TRUE(SameBits(C_force.data(), C0_force.data(), C_force.size())) << what;
          EXPECT_TRUE(SameBits(C.valuePtr(), C0.valuePtr(), C.nonZeros())) << what;
        }
      }
      // Not vacuous: the state is strained, so R and K carry the kernels' outputs.
      EXPECT_GT(U0, 0);
      EXPECT_GT(G0.norm(), 0);
      EXPECT_GT((D0 - G0).norm(), 0);  // the discrete gradient is not the gradient at q
      EXPECT_GT(C0_force.norm(), 0);
    }
  }
}

// The scalar path is the one a user can always ask for, and the environment variable names
// its field in every refusal.
TEST(BatchKernels, EnvironmentChoosesThePathAndRefusesUnknownOnes) {
  const char* saved = std::getenv("ANCF_KERNEL_ISA");
  const std::string restore = saved != nullptr ? saved : "";
  setenv("ANCF_KERNEL_ISA", "scalar", 1);
  EXPECT_EQ(DefaultKernelIsa(), KernelIsa::kScalar);
  setenv("ANCF_KERNEL_ISA", "avx3", 1);
  try {
    DefaultKernelIsa();
    ADD_FAILURE() << "an unknown path was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "ANCF_KERNEL_ISA");
    EXPECT_NE(std::string(e.what()).find("known: scalar, sse2, avx2, avx512"), std::string::npos) << e.what();
  }
  unsetenv("ANCF_KERNEL_ISA");
  const KernelIsa widest = DefaultKernelIsa();
  EXPECT_TRUE(KernelIsaSupported(widest));
  for (KernelIsa isa : kIsas) {
    if (KernelIsaSupported(isa)) {
      EXPECT_GE(KernelIsaWidth(widest), KernelIsaWidth(isa));
    }
  }
  if (!restore.empty()) setenv("ANCF_KERNEL_ISA", restore.c_str(), 1);
}

}  // namespace
}  // namespace ancf
