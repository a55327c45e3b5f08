#pragma once

// The project's one exception type for bad user input: every message starts with the path
// of the offending field (a JSON path for scene files, e.g. "beams[0].EI"), then says what
// is wrong and with which value. The command-line tool prints it and exits non-zero.
// Programming errors (a broken @pre) are not InputErrors: they abort through ANCF_CHECK.

#include <cstdio>
#include <cstdlib>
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

// Aborts with file and line when a caller breaks a documented precondition.
#define ANCF_CHECK(condition)                                                             \
  do {                                                                                    \
    if (!(condition)) {                                                                   \
      std::fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #condition); \
      std::abort();                                                                       \
    }                                                                                     \
  } while (false)
