cmake_minimum_required(VERSION 3.18)
project(ancf LANGUAGES CXX VERSION 0.1.0)

# Planar ANCF beams: SymPy-generated element kernels (generated/), a C++17 library on Eigen
# and Ceres (public headers include/ancf/, sources src/), the `ancf` tool, GoogleTest suites
# (tests/), Google Benchmark (benchmarks/) and an installed CMake package (find_package(ancf)).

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
# The Python package (python/, docs/python.md), when pybind11 and Debian's Python with NumPy
# are found; -DANCF_BUILD_PYTHON=OFF leaves it out.
option(ANCF_BUILD_PYTHON "Build the Python package ancf (pybind11)" ON)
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
# Header-only Lanczos eigensolvers (the sparse modes and buckling paths): a private,
# build-only dependency of the solvers, so the installed package needs nothing of it.
find_package(Spectra 1.0 CONFIG REQUIRED)
# Optional: multi-threaded element assembly (StaticSystem::Evaluate); without it, one thread.
find_package(OpenMP COMPONENTS CXX)

include(cmake/FindSympyPython.cmake)

if(ANCF_BUILD_PYTHON)
  # Debian's interpreter, where python3-numpy lives, even when another python3 is first on PATH.
  if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG QUIET)
  if(pybind11_FOUND)
    # The libraries go into a shared Python module.
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  else()
    message(STATUS "pybind11 not found (Debian: pybind11-dev): the Python package is not built")
    set(ANCF_BUILD_PYTHON OFF)
  endif()
endif()

# Public headers live in include/ancf/ (the installed API); the generated kernels' public
# headers reach users as <ancf/generated/...> through a link in the build tree and a copy in
# the install tree (install(FILES) in src/CMakeLists.txt); ancf/version.h is configured.
set(ANCF_BUILD_INCLUDE_DIR ${PROJECT_BINARY_DIR}/include)
file(MAKE_DIRECTORY ${ANCF_BUILD_INCLUDE_DIR}/ancf)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/generated ${ANCF_BUILD_INCLUDE_DIR}/ancf/generated SYMBOLIC)
configure_file(cmake/version.h.in ${ANCF_BUILD_INCLUDE_DIR}/ancf/version.h @ONLY)

if(ANCF_SYMPY_PYTHON)
  add_custom_target(regenerate
    COMMAND ${ANCF_SYMPY_PYTHON} ${PROJECT_SOURCE_DIR}/codegen/generate.py
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    COMMENT "Regenerating generated/ from codegen/ with ${ANCF_SYMPY_PYTHON}")
endif()

include(GNUInstallDirs)  # before src/: the targets' install include path uses it
if(ANCF_BUILD_PYTHON)
  set(ANCF_PYTHON_INSTALL_DIR
      ${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages
      CACHE STRING "Where cmake --install puts the Python package, relative to the prefix")
endif()
add_subdirectory(src)
include(cmake/Install.cmake)
if(ANCF_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(ANCF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ANCF_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
