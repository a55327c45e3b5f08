# The library, one target per layer; data flows element -> model -> solvers -> io -> the tool.
# Each target's public headers are in include/ancf/<layer>/; everything in src/ is internal.

# Every layer: the public headers (build and install trees) and, privately, src/.
function(ancf_layer target export_name)
  add_library(${target} STATIC ${ARGN})
  add_library(ancf::${export_name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})
  target_include_directories(${target}
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${ANCF_BUILD_INCLUDE_DIR}>
           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_features(${target} PUBLIC cxx_std_17)
  # A sanitized library is a different ABI for its users, an installed package's included:
  # they must compile with the sanitizers too (Eigen then allocates aligned memory its own
  # way, and a block freed by uninstrumented code is a bad free) and link their runtimes.
  if(ANCF_SANITIZE)
    target_compile_options(${target} INTERFACE -fsanitize=address,undefined)
    target_link_options(${target} INTERFACE -fsanitize=address,undefined)
  endif()
endfunction()

# Element: the generated kernels (one translation unit per formulation family, so they compile
# in parallel) and BeamElement. The benchmark-only expanded reference is not part of it.
set(ANCF_KERNEL_SOURCES
  ${PROJECT_SOURCE_DIR}/generated/chord_frame.cc
  ${PROJECT_SOURCE_DIR}/generated/gerstmayr_irschik.cc
  ${PROJECT_SOURCE_DIR}/generated/berzeri_shabana.cc
  ${PROJECT_SOURCE_DIR}/generated/element_loads.cc
  ${PROJECT_SOURCE_DIR}/generated/kernel_registry.cc)
# The batched kernels, one translation unit per instruction set, chosen at run time
# (element/kernel_isa.cc); only the ISA's own unit is compiled for it.
set(ANCF_BATCH_SOURCES element/batch_kernels_scalar.cc)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  list(APPEND ANCF_BATCH_SOURCES element/batch_kernels_sse2.cc element/batch_kernels_avx2.cc
       element/batch_kernels_avx512.cc)
  set_source_files_properties(element/batch_kernels_avx2.cc PROPERTIES COMPILE_OPTIONS -mavx2)
  set_source_files_properties(element/batch_kernels_avx512.cc PROPERTIES COMPILE_OPTIONS -mavx512f)
  set_source_files_properties(element/kernel_isa.cc PROPERTIES COMPILE_DEFINITIONS ANCF_X86_KERNELS)
endif()
# The kernels never read errno: sqrt becomes one instruction instead of a call guarded by a
# domain check (same results). No contraction into fused multiply-adds (with -march=native):
# every path then performs the same IEEE operations, so scalar and vector agree to the bit.
foreach(source ${ANCF_KERNEL_SOURCES} ${ANCF_BATCH_SOURCES})
  set_property(SOURCE ${source} APPEND PROPERTY COMPILE_OPTIONS -fno-math-errno -ffp-contract=off)
endforeach()
ancf_layer(ancf_element element element/beam_element.cc element/kernel_isa.cc ${ANCF_KERNEL_SOURCES}
           ${ANCF_BATCH_SOURCES})
target_link_libraries(ancf_element PUBLIC Eigen3::Eigen)

ancf_layer(ancf_model model model/beam_mesh.cc model/beam_sampling.cc model/model.cc model/model_builder.cc model/time_function.cc)
target_link_libraries(ancf_model PUBLIC ancf_element)

ancf_layer(ancf_solvers solvers
  loads/nodal_loads.cc
  assembly/discrete_gradient.cc
  assembly/force_assembler.cc
  assembly/mass_matrix.cc
  linalg/sparse_ldlt.cc
  dynamics/constraints.cc
  dynamics/dynamic_system.cc
  dynamics/energy_balance.cc
  solvers/static_solver.cc
  solvers/newton_solver.cc
  solvers/tangent_factorization.cc
  solvers/path_corrector.cc
  solvers/critical_points.cc
  solvers/arc_length.cc
  solvers/path_stability.cc
  solvers/ceres_solver.cc
  solvers/modes.cc
  solvers/lanczos.cc
  solvers/buckling.cc
  solvers/time_integration.cc
  solvers/implicit_integrators.cc
  solvers/explicit_runge_kutta.cc solvers/error_control.cc)
target_link_libraries(ancf_solvers PUBLIC ancf_model PRIVATE Ceres::ceres $<BUILD_INTERFACE:Spectra::Spectra>)
target_link_libraries(ancf_solvers PRIVATE $<TARGET_NAME_IF_EXISTS:OpenMP::OpenMP_CXX>)  # threaded assembly

ancf_layer(ancf_io io io/json_fields.cc io/scene_reader.cc io/result_files.cc io/summary_file.cc io/run_folder.cc io/static_output.cc
           io/dynamic_output.cc io/vtk_files.cc io/csv.cc)
target_link_libraries(ancf_io PUBLIC ancf_solvers PRIVATE nlohmann_json::nlohmann_json)

# ancf::ancf: the whole library.
add_library(ancf_library INTERFACE)
add_library(ancf::ancf ALIAS ancf_library)
set_target_properties(ancf_library PROPERTIES EXPORT_NAME ancf)
target_link_libraries(ancf_library INTERFACE ancf_io)

add_executable(ancf cli/ancf_main.cc cli/analysis_runs.cc cli/interrupt.cc cli/progress.cc)
target_include_directories(ancf PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ancf PRIVATE ancf::ancf)
# `ancf plot` hands over to the Python package: the build tree's, or the one installed beside
# the tool (bin/../<ANCF_PYTHON_INSTALL_DIR>).
if(ANCF_BUILD_PYTHON)
  target_compile_definitions(ancf PRIVATE ANCF_PYTHON_EXECUTABLE="${Python_EXECUTABLE}"
                                          ANCF_PYTHON_BUILD_DIR="${PROJECT_BINARY_DIR}/python"
                                          ANCF_PYTHON_INSTALL_DIR="${ANCF_PYTHON_INSTALL_DIR}")
endif()
