// libFuzzer target: arbitrary bytes through the scene reader (which checks every item through
// ModelBuilder and builds the Model) and, when they parse, one residual and tangent
// evaluation at the reference state.
//
// The contract under test (docs/scene-format.md, include/ancf/input_error.h): bad input is
// reported as an InputError naming its JSON path, nothing else. Any other exception escaping,
// a crash, an ASan/UBSan report, a leak or a timeout is a finding. How to build and run:
// fuzz/README.md.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <ancf/input_error.h>
#include <ancf/io/scene_reader.h>
#include <ancf/model/model.h>

#include "assembly/force_assembler.h"

namespace {

// The reader accepts up to 1e7 elements per beam, which is gigabytes of model: far above
// what one fuzz input may cost. Inputs whose beams ask for more than this in total are
// skipped before the reader builds their model, so memory and time per input stay bounded
// (~1 MB, < 10 ms).
constexpr double kMaxTotalElements = 2000;

double RequestedElements(const std::string& text) {
  const nlohmann::json root = nlohmann::json::parse(text, nullptr, false);
  double elements = 0;
  if (!root.is_object() || !root.contains("beams") || !root["beams"].is_array()) return elements;
  for (const nlohmann::json& beam : root["beams"]) {
    if (beam.is_object() && beam.contains("elements") && beam["elements"].is_number()) {
      elements += std::max(0.0, beam["elements"].get<double>());
    }
  }
  return elements;
}

void Run(const std::string& text) {
  if (RequestedElements(text) > kMaxTotalElements) return;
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
  try {
    const ancf::Model& model = scene.model;
    // Assembly at the reference: every element kernel and load once. Values may be
    // infinite for absurd stiffnesses (1e308); only crashes and UB count here.
    const ancf::ForceAssembler system(model);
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
