# Standalone project for the libFuzzer targets (fuzz/README.md): it builds the runtime
# libraries of the parent project with clang's fuzzer coverage instrumentation plus ASan and
# UBSan, without touching the main build. Configure with clang, e.g.
#
#   cmake -S fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++-14
#
# (fuzz/run.sh does this, runs the fuzzer and fails on any finding).
cmake_minimum_required(VERSION 3.18)
project(ancf_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "libFuzzer needs clang (Debian: clang, libclang-rt-14-dev); configure "
                      "with -DCMAKE_CXX_COMPILER=clang++-14, got ${CMAKE_CXX_COMPILER_ID}")
endif()
if(NOT CMAKE_BUILD_TYPE)
  # Optimized, with line numbers in the sanitizer reports.
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# Every library the parent builds gets edge-coverage instrumentation and the sanitizers;
# -fno-sanitize-recover makes the first UBSan report a crash libFuzzer records.
set(ANCF_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                    -fno-omit-frame-pointer)
add_compile_options(${ANCF_FUZZ_FLAGS})
add_link_options(-fsanitize=address,undefined)

# One thread: libFuzzer wants each input's run deterministic, and the assembly's optional
# OpenMP (libomp with clang, uninstrumented) would only add noise to the sanitizers.
set(CMAKE_DISABLE_FIND_PACKAGE_OpenMP TRUE)
set(ANCF_BUILD_TESTS OFF CACHE BOOL "" FORCE)
set(ANCF_BUILD_BENCHMARKS OFF CACHE BOOL "" FORCE)
set(ANCF_BUILD_PYTHON OFF CACHE BOOL "" FORCE)
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/.. ancf)

find_package(nlohmann_json 3 REQUIRED)  # the size pre-check; the parent's find is scoped to its folder
add_executable(scene_fuzzer scene_fuzzer.cc)
target_include_directories(scene_fuzzer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)  # ForceAssembler
target_link_libraries(scene_fuzzer PRIVATE ancf::ancf nlohmann_json::nlohmann_json)
target_link_options(scene_fuzzer PRIVATE -fsanitize=fuzzer)
