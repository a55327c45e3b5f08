# cmake --install: the libraries and their CMake package (find_package(ancf) gives ancf::ancf
# and the layer targets ancf::element, ancf::model, ancf::solvers, ancf::io), the public
# headers, the `ancf` tool, the docs, example scenes and example programs.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(ANCF_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/ancf)
install(TARGETS ancf_element ancf_model ancf_solvers ancf_io ancf_library EXPORT ancfTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ancf DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${ANCF_BUILD_INCLUDE_DIR}/ancf/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ancf)
# The generated headers the public ones include (the kernels' own headers stay internal).
install(FILES generated/kernel_types.h generated/kernel_registry.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ancf/generated)
install(EXPORT ancfTargets NAMESPACE ancf:: DESTINATION ${ANCF_CMAKE_DIR})
if(TARGET OpenMP::OpenMP_CXX)
  set(ANCF_USES_OPENMP TRUE)
else()
  set(ANCF_USES_OPENMP FALSE)
endif()
configure_package_config_file(cmake/ancfConfig.cmake.in ${PROJECT_BINARY_DIR}/ancfConfig.cmake
                              INSTALL_DESTINATION ${ANCF_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ancfConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ancfConfig.cmake ${PROJECT_BINARY_DIR}/ancfConfigVersion.cmake
        DESTINATION ${ANCF_CMAKE_DIR})

install(TARGETS ancf RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES README.md LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ancf/scenes FILES_MATCHING PATTERN "*.json")
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ancf/examples)
