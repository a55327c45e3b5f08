# Finds a Python interpreter with the SymPy version the committed kernels come from
# (codegen/SYMPY_VERSION). Machines may carry two Pythons: Debian's /usr/bin/python3 with
# python3-sympy, and another first on PATH with its own SymPy. Sets
#   ANCF_SYMPY_PYTHON      an interpreter with the pinned SymPy, or empty
#   ANCF_SYMPY_FOUND_NOTE  what was found, for the freshness test's skip message
file(READ ${PROJECT_SOURCE_DIR}/codegen/SYMPY_VERSION ANCF_PINNED_SYMPY)
string(STRIP "${ANCF_PINNED_SYMPY}" ANCF_PINNED_SYMPY)

set(ANCF_SYMPY_PYTHON "")
set(ANCF_SYMPY_FOUND_NOTE "")
set(_candidates /usr/bin/python3)
find_program(_path_python3 NAMES python3 NO_CACHE)
if(_path_python3)
  list(APPEND _candidates ${_path_python3})
endif()
list(REMOVE_DUPLICATES _candidates)
foreach(_python IN LISTS _candidates)
  if(NOT EXISTS ${_python})
    continue()
  endif()
  execute_process(COMMAND ${_python} -c "import sympy; print(sympy.__version__)"
                  OUTPUT_VARIABLE _version RESULT_VARIABLE _result ERROR_QUIET
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(_result EQUAL 0)
    string(APPEND ANCF_SYMPY_FOUND_NOTE "${_python} has SymPy ${_version}; ")
    if(_version STREQUAL ANCF_PINNED_SYMPY AND NOT ANCF_SYMPY_PYTHON)
      set(ANCF_SYMPY_PYTHON ${_python})
    endif()
  else()
    string(APPEND ANCF_SYMPY_FOUND_NOTE "${_python} has no SymPy; ")
  endif()
endforeach()
string(REGEX REPLACE "; $" "" ANCF_SYMPY_FOUND_NOTE "${ANCF_SYMPY_FOUND_NOTE}")
if(ANCF_SYMPY_PYTHON)
  message(STATUS "Code generator: ${ANCF_SYMPY_PYTHON} (SymPy ${ANCF_PINNED_SYMPY})")
else()
  message(STATUS "Code generator: no Python with SymPy ${ANCF_PINNED_SYMPY} "
                 "(${ANCF_SYMPY_FOUND_NOTE}); building from the committed kernels, "
                 "the freshness test will be skipped")
endif()
