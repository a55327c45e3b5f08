# Runtime libraries, one per layer; data flows scene -> model -> assembly -> solvers -> cli.
add_library(ancf_element STATIC element/beam_element.cc)
target_include_directories(ancf_element PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ancf_element PUBLIC ancf_generated Eigen3::Eigen)

add_library(ancf_scene STATIC scene/scene_reader.cc scene/time_function.cc)
target_link_libraries(ancf_scene PUBLIC ancf_element PRIVATE nlohmann_json::nlohmann_json)

add_library(ancf_static STATIC
  model/model.cc
  loads/nodal_loads.cc
  assembly/static_system.cc
  assembly/mass_matrix.cc
  solvers/modes.cc
  dynamics/constraints.cc
  dynamics/dynamic_system.cc
  solvers/implicit_integrators.cc
  solvers/explicit_runge_kutta.cc
  solvers/static_solver.cc
  solvers/newton_solver.cc
  assembly/sparse_ldlt.cc
  solvers/ceres_solver.cc
  output/static_output.cc
  output/dynamic_output.cc)
target_link_libraries(ancf_static PUBLIC ancf_scene PRIVATE Ceres::ceres nlohmann_json::nlohmann_json)
target_link_libraries(ancf_static PUBLIC $<TARGET_NAME_IF_EXISTS:OpenMP::OpenMP_CXX>)  # threaded assembly

add_executable(ancf cli/ancf_main.cc)
target_link_libraries(ancf PRIVATE ancf_static)
