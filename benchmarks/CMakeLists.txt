find_package(benchmark REQUIRED)

# The expanded reference kernels (sympy.diff of the energy, one CSE): measured against the
# structured ones, never linked by users.
add_library(ancf_expanded_reference STATIC ${PROJECT_SOURCE_DIR}/generated/expanded_reference.cc)
target_link_libraries(ancf_expanded_reference PUBLIC ancf::element)
target_compile_options(ancf_expanded_reference PRIVATE -fno-math-errno)
add_executable(ancf_benchmarks
  element_kernels_benchmark.cc
  batch_kernels_benchmark.cc
  kernel_alternatives_benchmark.cc
  force_assembler_benchmark.cc
  eigen_benchmark.cc
  ceres_newton_benchmark.cc
  dynamic_run_benchmark.cc
  static_solve_benchmark.cc)
target_include_directories(ancf_benchmarks PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/src)  # test helpers, internals
target_link_libraries(ancf_benchmarks PRIVATE ancf::ancf ancf_expanded_reference Ceres::ceres benchmark::benchmark_main)
# omp_set_num_threads for the 2-thread assembly cases (force_assembler_benchmark.cc).
target_link_libraries(ancf_benchmarks PRIVATE $<TARGET_NAME_IF_EXISTS:OpenMP::OpenMP_CXX>)

# Measurement that chose the Ceres defaults (docs/static-solver.md): a plain program.
add_executable(ancf_ceres_configurations ceres_configurations.cc)
target_include_directories(ancf_ceres_configurations PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/src)  # static_test_scenes.h, internals
target_link_libraries(ancf_ceres_configurations PRIVATE ancf::ancf)
