find_package(benchmark REQUIRED)
add_executable(ancf_benchmarks element_kernels_benchmark.cc kernel_alternatives_benchmark.cc
                               static_system_benchmark.cc)
target_include_directories(ancf_benchmarks PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # test helpers, scenes
target_link_libraries(ancf_benchmarks PRIVATE ancf_static Ceres::ceres benchmark::benchmark_main)

# Measurement that chose the Ceres defaults (docs/static-solver.md): a plain program.
add_executable(ancf_ceres_configurations ceres_configurations.cc)
target_include_directories(ancf_ceres_configurations PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # static_test_scenes.h
target_link_libraries(ancf_ceres_configurations PRIVATE ancf_static)
