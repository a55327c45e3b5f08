#pragma once

// The library's one exception type for bad user input: every message starts with the path
// of the offending item and field ("beams[0].EI", the same path whether the model came from a
// scene file or from ModelBuilder), then says what is wrong and with which value. Numerical
// trouble in a solve is not an InputError: solvers report it in their summary.

#include <stdexcept>
#include <string>

namespace ancf {

class InputError : public std::runtime_error {
 public:
  InputError(const std::string& path, const std::string& problem)
      : std::runtime_error(path + ": " + problem), path_(path) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace ancf
