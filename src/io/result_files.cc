#include "ancf/io/result_files.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <ancf/input_error.h>

namespace ancf {

void PrepareOutputDirectory(const std::string& directory) {
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error) throw InputError("output", "cannot create directory \"" + directory + "\": " + error.message());
  const std::string probe = directory + "/.ancf_write_test";
  {
    std::ofstream file(probe);
    if (!file) throw InputError("output", "cannot write in directory \"" + directory + "\": " + std::strerror(errno));
  }
  std::filesystem::remove(probe, error);
}

void WriteFileAtomically(const std::string& path, const std::string& text) {
  const std::string temporary = path + ".tmp";
  {
    std::ofstream file(temporary, std::ios::binary | std::ios::trunc);
    file << text;
    file.flush();
    if (!file) throw std::runtime_error("cannot write " + temporary);
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    throw std::runtime_error("cannot rename " + temporary + " to " + path + ": " + std::strerror(errno));
  }
}

}  // namespace ancf
