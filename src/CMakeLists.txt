# Runtime libraries, one per layer; data flows element -> (model, solvers: later) -> cli.
add_library(ancf_element STATIC element/beam_element.cc)
target_include_directories(ancf_element PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ancf_element PUBLIC ancf_generated Eigen3::Eigen)

add_executable(ancf cli/ancf_main.cc)
target_link_libraries(ancf PRIVATE ancf_element)
