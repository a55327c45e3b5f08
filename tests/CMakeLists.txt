find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per suite; each test case is a CTest test.
foreach(suite mass_matrix element_kernels chord_frame_energy formulations_compare element_loads
              element_validation scene_reader static_solver static_extreme
              static_structures modes buckling generalized_alpha mechanisms integrators
              assembly_threads kernel_counters sparse_ldlt library_api curved_beam run_folder result_files
              stability discrete_gradient step_control batch_kernels)
  add_executable(${suite}_test ${suite}_test.cc)
  target_include_directories(${suite}_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(${suite}_test PRIVATE ANCF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${suite}_test PRIVATE ancf::ancf GTest::gtest_main)
  # static_extreme's sweeps (slenderness 1e2..1e9, alpha 100, two turns, 10 000 elements)
  # belong to the stress matrix too (docs/stress-matrix.md).
  set(_labels)
  if(suite STREQUAL "static_extreme")
    set(_labels PROPERTIES LABELS stress)
  endif()
  gtest_discover_tests(${suite}_test DISCOVERY_TIMEOUT 60 ${_labels})
endforeach()

# Stress suites (docs/stress-matrix.md): every test labelled `stress`, run with
# `ctest -L stress` (about 60 s in a Release build).
foreach(suite stress_scaling stress_degenerate stress_dynamic stress_determinism stress_malformed
              stress_extremes)
  add_executable(${suite}_test ${suite}_test.cc)
  target_include_directories(${suite}_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${suite}_test PRIVATE ancf::ancf GTest::gtest_main)
  gtest_discover_tests(${suite}_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS stress)
endforeach()
# Long runs (docs/dynamics.md, "Long runs"): D1 for 100 s, D3 for 1000 s; label `stress`,
# named LongRun*, which the sanitizer pass of .ci/run leaves out (their code paths run in the
# short tests; under the sanitizers these would take ~20 minutes).
add_executable(long_run_test long_run_test.cc)
target_include_directories(long_run_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(long_run_test PRIVATE ANCF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(long_run_test PRIVATE ancf::ancf GTest::gtest_main)
gtest_discover_tests(long_run_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS stress)
target_link_libraries(stress_malformed_test PRIVATE nlohmann_json::nlohmann_json)  # reads its data file
# Sets the thread count itself (without OpenMP the test is skipped).
target_link_libraries(assembly_threads_test PRIVATE $<TARGET_NAME_IF_EXISTS:OpenMP::OpenMP_CXX>)
target_link_libraries(result_files_test PRIVATE nlohmann_json::nlohmann_json)  # reads summary.json
# The command line's result files do not depend on the thread count: a static cantilever of
# 5 000 elements and a dynamic one of 2 000 (the assembly is threaded from 1 000 elements,
# src/assembly/force_assembler.cc), each run with OMP_NUM_THREADS=1 and 2, compared byte for
# byte (summary.json holds wall times, so the CSV files are compared).
set(_dir ${CMAKE_CURRENT_BINARY_DIR}/threads)
set(_beam [=["beams": [{"name": "c", "start": [0, 0], "direction": [1, 0], "length": 1, "EA": 1e7, "EI": 1, "rhoA": 1, "formulation": "gerstmayr_irschik", "elements": ]=])
set(_tail [=["supports": [{"type": "clamp", "beam": "c", "node": "start"}], "output": {"nodes": [{"beam": "c", "node": "end"}]}]=])
file(WRITE ${_dir}/static.json "{${_beam}5000}], ${_tail}, \"loads\": [{\"type\": \"force\", \"beam\": \"c\", \"node\": \"end\", \"value\": [0, -3]}], \"analysis\": {\"type\": \"static\"}}")
file(WRITE ${_dir}/dynamic.json "{${_beam}2000}], ${_tail}, \"loads\": [{\"type\": \"gravity\", \"value\": [0, -1]}], \"analysis\": {\"type\": \"dynamic\", \"end_time\": 0.01, \"time_step\": 0.002}}")
add_test(NAME stress_cli_output_independent_of_threads
         COMMAND sh -c "set -e; d=${_dir}; rm -rf $d/s1 $d/s2 $d/d1 $d/d2; for n in 1 2; do OMP_NUM_THREADS=$n $<TARGET_FILE:ancf> static $d/static.json -o $d/s$n; OMP_NUM_THREADS=$n $<TARGET_FILE:ancf> dynamic $d/dynamic.json -o $d/d$n; done; cmp $d/s1/shape.csv $d/s2/shape.csv; cmp $d/s1/load_path.csv $d/s2/load_path.csv; cmp $d/d1/time_series.csv $d/d2/time_series.csv; echo identical")
set_tests_properties(stress_cli_output_independent_of_threads PROPERTIES LABELS stress PASS_REGULAR_EXPRESSION "identical")

# generated/ must equal what codegen/ emits with the pinned SymPy (exit 77 = skipped, with
# the reason printed: no such SymPy on this machine).
if(ANCF_SYMPY_PYTHON)
  add_test(NAME generated_kernels_are_fresh
           COMMAND ${ANCF_SYMPY_PYTHON} ${PROJECT_SOURCE_DIR}/codegen/generate.py --check)
else()
  add_test(NAME generated_kernels_are_fresh
           COMMAND ${CMAKE_COMMAND} -E echo
                   "SKIPPED: no Python with SymPy ${ANCF_PINNED_SYMPY} (${ANCF_SYMPY_FOUND_NOTE}); install python3-sympy to check generated/")
  set(_skip_forced TRUE)
endif()
set_tests_properties(generated_kernels_are_fresh PROPERTIES SKIP_RETURN_CODE 77)
if(_skip_forced)
  set_tests_properties(generated_kernels_are_fresh PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:")
endif()

# The command-line tool's demo runs and prints every formulation.
add_test(NAME cli_demo COMMAND ancf demo)
set_tests_properties(cli_demo PROPERTIES
  PASS_REGULAR_EXPRESSION "berzeri_shabana \\(gauss_5_3\\).*strain energy U = [0-9]")
add_test(NAME cli_rejects_unknown_command COMMAND ancf frobnicate)
set_tests_properties(cli_rejects_unknown_command PROPERTIES WILL_FAIL TRUE)

# Every scene in scenes/ runs through the command-line tool (the command its analysis type
# names) and must converge (exit 0).
file(GLOB ANCF_SCENES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenes/*.json)
foreach(scene IN LISTS ANCF_SCENES)
  get_filename_component(name ${scene} NAME_WE)
  file(READ ${scene} text)
  set(command static)
  if(text MATCHES "\"type\": *\"modes\"")
    set(command modes)
  elseif(text MATCHES "\"type\": *\"buckling\"")
    set(command buckling)
  elseif(text MATCHES "\"type\": *\"dynamic\"")
    set(command dynamic)
  endif()
  add_test(NAME scene_${name}
           COMMAND ancf ${command} ${scene} -o ${CMAKE_CURRENT_BINARY_DIR}/scenes/${name})
endforeach()
# S3: the first clamped-free frequency is (beta_1 L)^2 = 3.5160153 (16 elements: 1.3e-7 off).
set_tests_properties(scene_s3_clamped_free_modes PROPERTIES PASS_REGULAR_EXPRESSION "mode 1: omega 3\\.51601")
# B1: about the preload 5 the linearization lands between the linear buckling load
# P_E / (1 - 2 P_E/EA) = 9.871553 and the bifurcation N (1 - N/EA) = P_E, N = 9.870578.
set_tests_properties(scene_b1_pinned_column_buckling PROPERTIES PASS_REGULAR_EXPRESSION "mode 1: buckling load factor 9\\.8708")

# The command line fails loudly and keeps what it computed: bad input exits 2 naming the
# field; a solve that stops at a limit point exits 1 with complete result files; an output
# folder that cannot be written is refused before solving.
add_test(NAME cli_static_bad_input
         COMMAND sh -c "$<TARGET_FILE:ancf> static ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_scene.json -o ${CMAKE_CURRENT_BINARY_DIR}/bad; echo exit=$?")
set_tests_properties(cli_static_bad_input PROPERTIES
  PASS_REGULAR_EXPRESSION "error: beams\\[0\\]\\.EI: must be >= 0, got -1.*exit=2")
add_test(NAME cli_static_failure_keeps_results
         COMMAND sh -c "rm -rf ${CMAKE_CURRENT_BINARY_DIR}/limit; $<TARGET_FILE:ancf> static ${CMAKE_CURRENT_SOURCE_DIR}/data/limit_point_scene.json -o ${CMAKE_CURRENT_BINARY_DIR}/limit; test $? -eq 1 && grep -q '\"usable\": false' ${CMAKE_CURRENT_BINARY_DIR}/limit/summary.json && grep -q 'limit point' ${CMAKE_CURRENT_BINARY_DIR}/limit/summary.json && test $(wc -l < ${CMAKE_CURRENT_BINARY_DIR}/limit/load_path.csv) -gt 2 && test -s ${CMAKE_CURRENT_BINARY_DIR}/limit/shape.csv")
# Modes about a path that stopped at its limit point are about the last converged state, and
# say so (exit 1: the path did not reach its end).
add_test(NAME cli_modes_about_the_last_converged_state
         COMMAND sh -c "d=${CMAKE_CURRENT_BINARY_DIR}/limit_modes; rm -rf $d; sed 's/\"type\": \"static\"/\"type\": \"modes\", \"modes\": 3/; s/\"formulation\"/\"rhoA\": 1, \"formulation\"/' ${CMAKE_CURRENT_SOURCE_DIR}/data/limit_point_scene.json > $d.json; $<TARGET_FILE:ancf> modes $d.json -o $d; echo exit=$?; cat $d/modes.json")
set_tests_properties(cli_modes_about_the_last_converged_state PROPERTIES
  PASS_REGULAR_EXPRESSION "modes about the last converged state of the static path, at load factor 0\\.[0-9]+ \\(the path's status: not_converged\\).*exit=1.*\"about\": \"about the last converged state")
# ancf buckling with output.vtk: a series per buckling mode beside the CSV and JSON files.
add_test(NAME cli_buckling_writes_its_files
         COMMAND sh -c "set -e; d=${CMAKE_CURRENT_BINARY_DIR}/buckling_vtk; rm -rf $d; sed 's/\"preload\": 5}/\"preload\": 5}, \"output\": {\"vtk\": true}/' ${PROJECT_SOURCE_DIR}/scenes/b1_pinned_column_buckling.json > $d.json; $<TARGET_FILE:ancf> buckling $d.json -o $d; test -s $d/buckling_03.pvd; test $(wc -l < $d/buckling.csv) -eq 4; test $(wc -l < $d/buckling_shapes.csv) -eq 124; grep -q '\"base_load_factor\": 5.0' $d/buckling.json; echo written")
set_tests_properties(cli_buckling_writes_its_files PROPERTIES PASS_REGULAR_EXPRESSION "written")
add_test(NAME cli_static_refuses_dynamic_scene
         COMMAND sh -c "$<TARGET_FILE:ancf> static ${PROJECT_SOURCE_DIR}/scenes/d1_flexible_pendulum.json -o ${CMAKE_CURRENT_BINARY_DIR}/wrong; echo exit=$?")
set_tests_properties(cli_static_refuses_dynamic_scene PROPERTIES
  PASS_REGULAR_EXPRESSION "error: analysis.type: ancf static needs \"static\", got \"dynamic\".*exit=2")
add_test(NAME cli_static_unwritable_output
         COMMAND sh -c "$<TARGET_FILE:ancf> static ${PROJECT_SOURCE_DIR}/scenes/s1_tip_load_chord_frame.json -o /proc/ancf-cannot-write; echo exit=$?")
set_tests_properties(cli_static_unwritable_output PROPERTIES
  PASS_REGULAR_EXPRESSION "error: output: cannot create directory \"/proc/ancf-cannot-write\".*exit=2")

# A dynamic run that fails (Newton at the smallest step: a soft beam wound up by a large
# moment) exits 1 naming the cause, with the time series up to the failure and the summary on disk.
add_test(NAME cli_dynamic_failure_keeps_results
         COMMAND sh -c "rm -rf ${CMAKE_CURRENT_BINARY_DIR}/dynamic_fail; $<TARGET_FILE:ancf> dynamic ${CMAKE_CURRENT_SOURCE_DIR}/data/dynamic_failure_scene.json -o ${CMAKE_CURRENT_BINARY_DIR}/dynamic_fail; test $? -eq 1 && grep -q '\"status\": \"not_converged\"' ${CMAKE_CURRENT_BINARY_DIR}/dynamic_fail/summary.json && grep -q 'Newton did not converge at t = ' ${CMAKE_CURRENT_BINARY_DIR}/dynamic_fail/summary.json && test $(wc -l < ${CMAKE_CURRENT_BINARY_DIR}/dynamic_fail/time_series.csv) -gt 100")
# An explicit scheme on a stiff scene is refused before it starts, naming the field.
add_test(NAME cli_dynamic_refuses_absurd_explicit_step
         COMMAND sh -c "sed 's/\"end_time\"/\"integrator\": \"rk4\", \"end_time\"/' ${PROJECT_SOURCE_DIR}/scenes/d1_flexible_pendulum.json | sed 's/\"rho_infinity\": 1.0,//; s/\"EA\": 1260/\"EA\": 1e9/' > ${CMAKE_CURRENT_BINARY_DIR}/stiff_rk4.json && $<TARGET_FILE:ancf> dynamic ${CMAKE_CURRENT_BINARY_DIR}/stiff_rk4.json -o ${CMAKE_CURRENT_BINARY_DIR}/stiff_rk4; echo exit=$?")
set_tests_properties(cli_dynamic_refuses_absurd_explicit_step PROPERTIES
  PASS_REGULAR_EXPRESSION "error: analysis.time_step: rk4 is unstable at this step.*exit=2")
# A run that diverges is stopped, not reported as converged: D2 with rho_inf = 1 (index-3
# multipliers undamped) blows up near t = 13.4 s (14.8 s with full Newton); the energy balance guard stops it (exit 1),
# and the summary carries the warning about rho_inf = 1 with multipliers.
add_test(NAME cli_dynamic_divergence_is_stopped
         COMMAND sh -c "sed 's/\"rho_infinity\": 0.8/\"rho_infinity\": 1.0/; s/\"end_time\": 30/\"end_time\": 15.5/' ${PROJECT_SOURCE_DIR}/scenes/d2_spin_up_w6.json > ${CMAKE_CURRENT_BINARY_DIR}/d2_rho1.json && $<TARGET_FILE:ancf> dynamic ${CMAKE_CURRENT_BINARY_DIR}/d2_rho1.json -o ${CMAKE_CURRENT_BINARY_DIR}/d2_rho1; echo exit=$?")
set_tests_properties(cli_dynamic_divergence_is_stopped PROPERTIES
  PASS_REGULAR_EXPRESSION "not_converged \\(the energy balance is lost.*warning: rho_infinity = 1 leaves the index-3 multipliers undamped.*exit=1")

# The command line's grammar: `run` takes any analysis, options in any order, a missing
# option value and an unknown option are named, --version and per-command --help answer.
set(_s1 ${PROJECT_SOURCE_DIR}/scenes/s1_tip_load_gerstmayr_irschik.json)
add_test(NAME cli_run_dispatches_and_takes_options_in_any_order
         COMMAND sh -c "set -e; d=${CMAKE_CURRENT_BINARY_DIR}/cli_run; rm -rf $d; $<TARGET_FILE:ancf> run -o $d/s ${_s1}; $<TARGET_FILE:ancf> run ${PROJECT_SOURCE_DIR}/scenes/s3_clamped_free_modes.json --output $d/m; test -s $d/s/summary.json; test -s $d/m/modes.csv; echo dispatched")
set_tests_properties(cli_run_dispatches_and_takes_options_in_any_order PROPERTIES PASS_REGULAR_EXPRESSION "dispatched")
add_test(NAME cli_missing_option_value_is_named
         COMMAND sh -c "$<TARGET_FILE:ancf> run ${_s1} -o; echo exit=$?; $<TARGET_FILE:ancf> run ${_s1} --fast; echo exit=$?")
set_tests_properties(cli_missing_option_value_is_named PROPERTIES
  PASS_REGULAR_EXPRESSION "error: command line: -o needs a directory.*exit=2.*unknown option \"--fast\".*exit=2")
add_test(NAME cli_version_and_command_help
         COMMAND sh -c "$<TARGET_FILE:ancf> --version; $<TARGET_FILE:ancf> dynamic --help")
set_tests_properties(cli_version_and_command_help PROPERTIES
  PASS_REGULAR_EXPRESSION "ancf ${PROJECT_VERSION}\n.*usage: ancf dynamic SCENE.json")

# Progress in a log (stderr not a terminal): one plain line per load step, no carriage
# returns; --quiet: nothing on stderr; the report on stdout either way.
add_test(NAME cli_progress_in_a_log_is_lines
         COMMAND sh -c "d=${CMAKE_CURRENT_BINARY_DIR}/progress; $<TARGET_FILE:ancf> run ${_s1} -o $d/s > $d.out 2> $d.err; test $(grep -c '^\\[.*\\] *[0-9]* % static: step [0-9]* at load factor' $d.err) -eq 10 && ! grep -q \"$(printf '\\r')\" $d.err && grep -q 'static: step 10 at load factor 1:' $d.err && $<TARGET_FILE:ancf> run ${_s1} -o $d/q --quiet > $d.out 2> $d.quiet && test ! -s $d.quiet && grep -q 'results in' $d.out && echo lines")
set_tests_properties(cli_progress_in_a_log_is_lines PROPERTIES PASS_REGULAR_EXPRESSION "^lines")

# The installed package as a user meets it (README, "Using the library"): install into a
# temporary prefix, build examples/cantilever_tip_load against it with find_package(ancf),
# run it and compare its tip with the CLI's on the same scene.
add_test(NAME installed_example_matches_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_example_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install_example)
set_tests_properties(installed_example_matches_cli PROPERTIES PASS_REGULAR_EXPRESSION "installed example agrees with the CLI" TIMEOUT 600)

# The Python package's pytest suites (tests/python, docs/python.md), on the build tree's
# package; pytest's own summary line closes the output.
if(ANCF_BUILD_PYTHON)
  add_test(NAME python_package
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_package PROPERTIES TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;ANCF_SOURCE_DIR=${PROJECT_SOURCE_DIR};ANCF_TOOL=$<TARGET_FILE:ancf>;MPLBACKEND=Agg")
endif()

# Fault injection on the results folder (docs/results-folder.md): runs killed at random points
# and rerun, several runs into one folder, a full file system, unwritable targets and each
# out-of-range setting; after every run the folder must hold one run's files, each whole.
find_program(ANCF_FAULTS_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
foreach(case kill_static kill_dynamic concurrent full_disk unwritable ranges)
  add_test(NAME faults_${case}
           COMMAND ${ANCF_FAULTS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/faults/faults.py ${case}
                   --ancf $<TARGET_FILE:ancf> --work ${CMAKE_CURRENT_BINARY_DIR}/faults)
  # Alone: they share a work folder, fill file systems and time signals against a running solve.
  set_tests_properties(faults_${case} PROPERTIES LABELS faults SKIP_RETURN_CODE 77 TIMEOUT 900 RUN_SERIAL TRUE)
endforeach()
