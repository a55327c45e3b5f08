#include "io/summary_file.h"

#include <fstream>

#include <ancf/io/result_files.h>

namespace ancf {

void WriteSummaryFile(const std::string& directory, nlohmann::ordered_json summary) {
  const std::string path = directory + "/summary.json";
  std::ifstream file(path);
  if (file) {
    const nlohmann::ordered_json earlier = nlohmann::ordered_json::parse(file, nullptr, false);
    if (!earlier.is_discarded() && earlier.is_object() && earlier.contains("run")) summary["run"] = earlier["run"];
  }
  WriteFileAtomically(path, summary.dump(2) + "\n");
}

}  // namespace ancf
