find_package(benchmark REQUIRED)
add_executable(ancf_benchmarks element_kernels_benchmark.cc)
target_link_libraries(ancf_benchmarks PRIVATE ancf_element benchmark::benchmark_main)

# Measurement that chose the Ceres defaults (docs/static-solver.md): a plain program.
add_executable(ancf_ceres_configurations ceres_configurations.cc)
target_link_libraries(ancf_ceres_configurations PRIVATE ancf_static)
