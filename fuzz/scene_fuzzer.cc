// libFuzzer target: arbitrary bytes through the scene reader and, when they parse, through
// Model::Build and one residual and tangent evaluation at the reference state.
//
// The contract under test (docs/scene-format.md, src/common/input_error.h): bad input is
// reported as an InputError naming its JSON path, nothing else. Any other exception escaping,
// a crash, an ASan/UBSan report, a leak or a timeout is a finding. How to build and run:
// fuzz/README.md.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <Eigen/Core>

#include "assembly/static_system.h"
#include "common/input_error.h"
#include "model/model.h"
#include "scene/scene_reader.h"

namespace {

// The reader accepts up to 1e7 elements per beam, which is gigabytes of model: far above
// what one fuzz input may cost. Scenes above this total are parsed (the reader is fully
// exercised) but not built, so memory and time per input stay bounded (~1 MB, < 10 ms).
constexpr long long kMaxTotalElements = 2000;

void Run(const std::string& text) {
  ancf::Scene scene;
  try {
    scene = ancf::ParseScene(text);
  } catch (const ancf::InputError& error) {
    // The message as the command line prints it (what(), a C string) must keep the documented
    // "<path>: <problem>" form: a NUL in a field name once cut it short
    // (fuzz/crashes/nul-in-field-name.json).
    if (std::string(error.what()).find(": ") == std::string::npos) {
      std::fprintf(stderr, "InputError without \"path: problem\": %s\n", error.what());
      std::abort();
    }
    return;
  }
  long long elements = 0;
  for (const ancf::BeamSpec& beam : scene.beams) elements += beam.elements;
  if (elements > kMaxTotalElements) return;

  try {
    const ancf::Model model = ancf::Model::Build(scene);
    // Assembly at the reference: every element kernel and load once. Values may be
    // infinite for absurd stiffnesses (1e308); only crashes and UB count here.
    const ancf::StaticSystem system(model);
    Eigen::VectorXd residual;
    ancf::SparseMatrix tangent;
    system.Evaluate(model.ReferenceDofs(), 1.0, &residual, &tangent);
  } catch (const ancf::InputError&) {
    // Conflicting constraints and the like: reported by path, as documented.
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Run(std::string(reinterpret_cast<const char*>(data), size));
  return 0;
}
