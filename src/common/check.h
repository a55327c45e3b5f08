#pragma once

// Aborts with file and line when a caller breaks a documented precondition (a programming
// error, never bad user input: that is an InputError).

#include <cstdio>
#include <cstdlib>

#define ANCF_CHECK(condition)                                                            \
  do {                                                                                   \
    if (!(condition)) {                                                                  \
      std::fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #condition); \
      std::abort();                                                                      \
    }                                                                                    \
  } while (false)
