cmake_minimum_required(VERSION 3.18)
project(ancf LANGUAGES CXX VERSION 0.1.0)

# Planar ANCF beams: SymPy-generated element kernels (generated/), a C++17 runtime on Eigen
# and Ceres (src/), GoogleTest suites (tests/) and Google Benchmark (benchmarks/).

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ANCF_WERROR "Treat compiler warnings as errors" OFF)
option(ANCF_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ANCF_BUILD_TESTS "Build the GoogleTest suites" ON)
option(ANCF_BUILD_BENCHMARKS "Build the Google Benchmark executable" ON)
# Whole build, so every translation unit agrees on Eigen's vector alignment; binaries then run
# only on CPUs like the build machine's (benchmarks/README.md gives the measured gain).
option(ANCF_NATIVE "Compile for the build machine's CPU (-march=native): not portable" OFF)

add_compile_options(-Wall -Wextra)
if(ANCF_WERROR)
  add_compile_options(-Werror)
endif()
if(ANCF_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(ANCF_NATIVE)
  add_compile_options(-march=native)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# Optional: multi-threaded element assembly (StaticSystem::Evaluate); without it, one thread.
find_package(OpenMP COMPONENTS CXX)

include(cmake/FindSympyPython.cmake)

# Generated kernels: one translation unit per formulation family, so they compile in parallel.
file(GLOB ANCF_GENERATED_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/generated/*.cc)
add_library(ancf_generated STATIC ${ANCF_GENERATED_SOURCES})
target_include_directories(ancf_generated PUBLIC ${PROJECT_SOURCE_DIR}/generated)
target_link_libraries(ancf_generated PUBLIC Eigen3::Eigen)
# The kernels never read errno: sqrt becomes one instruction instead of a call guarded by a
# domain check (same results).
target_compile_options(ancf_generated PRIVATE -fno-math-errno)

if(ANCF_SYMPY_PYTHON)
  add_custom_target(regenerate
    COMMAND ${ANCF_SYMPY_PYTHON} ${PROJECT_SOURCE_DIR}/codegen/generate.py
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    COMMENT "Regenerating generated/ from codegen/ with ${ANCF_SYMPY_PYTHON}")
endif()

add_subdirectory(src)

if(ANCF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ANCF_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
