find_package(GTest REQUIRED)
include(GoogleTest)

# ftlab_add_test(NAME SOURCES... [LIBS ...]): one GoogleTest binary, tests discovered by ctest.
function(ftlab_add_test name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    FTLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FTLAB_BINARY="$<TARGET_FILE:ftlab>"
    FTLAB_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp"
    FTLAB_LAW_DIR="${CMAKE_BINARY_DIR}/laws")
  # Shipped scenarios name the example law library; test binaries find it through the path.
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "FTLAB_LAW_PATH=${CMAKE_BINARY_DIR}/laws")
  add_dependencies(${name} ftlab_admittance)
endfunction()

# Pure math: links ftlab_math only (no MuJoCo).
ftlab_add_test(math_tests
  orientation/rotation_test.cc
  metrics/step_metrics_test.cc
  metrics/metric_names_test.cc
  metrics/streaming_test.cc
  common/progress_test.cc
  control/joint_pd_test.cc
  control/pid_test.cc
  control/position_regulator_test.cc
  control/ft_feedback_test.cc
  control/laws_test.cc
  control/builtin_laws_test.cc
  control/ft_pid_parts_test.cc
  control/surface_normal_test.cc
  control/compliance_law_test.cc
  metrics/run_metrics_test.cc
  drives/dc_motor_test.cc
  plan/profile_test.cc
  plan/path_test.cc
  LIBS ftlab_math)

# The operations' parts: one folder each under ops/ (a new part's tests are found by the glob).
file(GLOB FTLAB_OPS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ops/*/*_test.cc)

ftlab_add_test(lib_tests
  io/atomic_file_test.cc
  ops/registry_test.cc
  ${FTLAB_OPS_TESTS}
  scenario/scenario_test.cc
  scenario/scenario_mutation_test.cc
  scenario/key_spec_test.cc
  scenario/law_library_test.cc
  sim/arm_model_test.cc
  sim/runner_test.cc
  sim/ft_physics_test.cc
  sim/tasks_test.cc
  sim/loads_test.cc
  sim/drive_stage_test.cc
  sim/faults_test.cc
  sim/timeseries_log_test.cc
  sim/contact_stage_test.cc
  model/mujoco_errors_test.cc
  model/contact_probe_test.cc
  ik/ik_solver_test.cc
  plan/program_test.cc
  LIBS ftlab_lib)

ftlab_add_test(cli_tests app/cli_test.cc LIBS ftlab_lib)
add_dependencies(cli_tests ftlab ftlab_reference)

ftlab_add_test(study_tests study/study_test.cc LIBS ftlab_lib)
add_dependencies(study_tests ftlab)

ftlab_add_test(plant_tests sim/plant_test.cc LIBS ftlab_lib)
add_dependencies(plant_tests ftlab)

# Regression: every shipped scenario against its expect: bounds, through the CLI.
# In the Release build also against the stored baselines (tests/baselines: every metric within
# its tolerance), with a JUnit report; the ASan build (-O2, another rounding) checks bounds only.
if(FTLAB_SANITIZE)
  add_test(NAME ftlab_check COMMAND ftlab check WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
else()
  add_test(NAME ftlab_check
           COMMAND ftlab check --baseline tests/baselines --junit ${CMAKE_BINARY_DIR}/check-junit.xml
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()

ftlab_add_test(render_tests render/render_test.cc io/output_path_test.cc LIBS ftlab_render)
ftlab_add_test(commands_tests commands/commands_test.cc commands/render_command_test.cc
  LIBS ftlab_commands)
add_dependencies(render_tests ftlab)

# Every scalar metric of the shipped scenarios recomputed from timeseries.csv and scenario.yaml by
# code that shares nothing with src/metrics (Debian's python3 with numpy and yaml).
find_program(FTLAB_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_test(NAME metrics_recomputed_from_timeseries
         COMMAND ${FTLAB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/recompute/recompute_metrics.py
                 --ftlab $<TARGET_FILE:ftlab> scenarios/fig3_positioning.yaml
                 scenarios/fig4_force.yaml scenarios/fig5_torque.yaml scenarios/hold.yaml
                 scenarios/pose_targets.yaml scenarios/fig4_admittance.yaml
                 scenarios/follow_line.yaml scenarios/follow_curve.yaml scenarios/screw.yaml
                 examples/scenarios/follow_line_program.yaml
                 examples/scenarios/follow_line_then_move.yaml
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# The Python package (pytest from Debian's python3-pytest), against the CLI's outputs and the CSV
# recomputation.
if(FTLAB_BUILD_PYTHON)
  add_test(NAME python_tests
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_tests PROPERTIES ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;FTLAB_BINARY=$<TARGET_FILE:ftlab>;FTLAB_SOURCE_DIR=${PROJECT_SOURCE_DIR};FTLAB_LAW_PATH=${CMAKE_BINARY_DIR}/laws")
endif()

# The Slurm sweep on a real single-node cluster started by the test (root: always runs; other
# users: skipped with the reason). Not in the sanitizer build (the same script, a slower binary).
if(NOT FTLAB_SANITIZE)
  add_test(NAME slurm_sweep
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_sweep_test.sh $<TARGET_FILE:ftlab>)
  set_tests_properties(slurm_sweep PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
endif()

# Law libraries that misbehave on purpose (throw, crash, hang, bad parameters), for the hostile
# tests: build/laws/libftlab_hostile.so and libftlab_throwing_registration.so; never installed.
foreach(lib hostile throwing_registration)
  add_library(ftlab_${lib} MODULE hostile/laws/${lib}.cc)
  target_include_directories(ftlab_${lib} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(ftlab_${lib} PRIVATE Eigen3::Eigen)
  set_target_properties(ftlab_${lib} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/laws)
  add_dependencies(ftlab ftlab_${lib})
endforeach()

# Hostile input by class, against the binary (both builds: under ASan/UBSan too).
add_test(NAME hostile_tests
         COMMAND ${FTLAB_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/hostile
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# Alone (RUN_SERIAL): its stop-within-0.5-s checks time the program, not a machine that other
# tests keep busy; under ASan/UBSan (code 2-3x slower) the bound is 1.5 s.
if(FTLAB_SANITIZE)
  set(FTLAB_STOP_S 1.5)
else()
  set(FTLAB_STOP_S 0.5)
endif()
set_tests_properties(hostile_tests PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE ENVIRONMENT
  "FTLAB_BINARY=$<TARGET_FILE:ftlab>;FTLAB_SOURCE_DIR=${PROJECT_SOURCE_DIR};FTLAB_LAW_PATH=${CMAKE_BINARY_DIR}/laws;FTLAB_STOP_S=${FTLAB_STOP_S}")

# The manual: the generated reference is current and covers every key, metric and command; the
# site builds with mkdocs --strict (Debian's mkdocs + mkdocs-material, from scripts/setup.sh).
add_test(NAME docs_reference
         COMMAND ${FTLAB_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/docs
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(docs_reference PROPERTIES TIMEOUT 300 ENVIRONMENT
  "FTLAB_SOURCE_DIR=${PROJECT_SOURCE_DIR};FTLAB_BUILD_DIR=${CMAKE_BINARY_DIR}")
add_dependencies(lib_tests ftlab_reference)
