# The Python package `ancf` (docs/python.md): the compiled module ancf._ancf (pybind11; it
# includes only the public headers) and the pure-Python modules beside it, laid out in
# build/python/ancf so that PYTHONPATH=build/python imports the build tree, and installed
# into the Python site directory under the install prefix.
pybind11_add_module(_ancf NO_EXTRAS bindings/module.cc bindings/model_bindings.cc bindings/solver_bindings.cc
                    bindings/element_bindings.cc)
target_link_libraries(_ancf PRIVATE ancf::ancf)
set(ANCF_PYTHON_BUILD_DIR ${PROJECT_BINARY_DIR}/python/ancf)
set_target_properties(_ancf PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${ANCF_PYTHON_BUILD_DIR})

file(GLOB ANCF_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ancf/*.py)
set(_copied)
foreach(source ${ANCF_PYTHON_SOURCES})
  get_filename_component(name ${source} NAME)
  add_custom_command(OUTPUT ${ANCF_PYTHON_BUILD_DIR}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy ${source} ${ANCF_PYTHON_BUILD_DIR}/${name}
                     DEPENDS ${source})
  list(APPEND _copied ${ANCF_PYTHON_BUILD_DIR}/${name})
endforeach()
add_custom_target(ancf_python ALL DEPENDS ${_copied} _ancf)

install(TARGETS _ancf LIBRARY DESTINATION ${ANCF_PYTHON_INSTALL_DIR}/ancf)
install(FILES ${ANCF_PYTHON_SOURCES} DESTINATION ${ANCF_PYTHON_INSTALL_DIR}/ancf)
