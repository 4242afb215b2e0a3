cmake_minimum_required(VERSION 3.18)
project(ftlab VERSION 0.1.0 LANGUAGES CXX)

# ftlab: robot force-torque testbed on MuJoCo. One library (ftlab_lib) plus a thin CLI (ftlab).
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FTLAB_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FTLAB_BUILD_PYTHON "Build the Python package (pybind11; Debian's /usr/bin/python3)" ON)
if(FTLAB_BUILD_PYTHON)
  # The static libraries go into the Python module too. No semantic interposition: functions
  # inline across the library as without -fPIC (the loop's cost is unchanged).
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options(-fno-semantic-interposition)
endif()
option(FTLAB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(FTLAB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(mujoco REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenSSL REQUIRED)  # SHA-256 of the manifests (libcrypto)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

# Pure math: orientation, control laws, metrics. Never includes mujoco.h (tested alone).
add_library(ftlab_math STATIC
  src/orientation/rotation.cc
  src/control/joint_pd.cc
  src/control/pid.cc
  src/control/position_regulator.cc
  src/control/ft_feedback.cc
  src/control/laws.cc
  src/control/builtin_laws.cc
  src/control/compliance_law.cc
  src/control/surface_normal.cc
  src/drives/dc_motor.cc
  src/plan/profile.cc
  src/plan/path.cc
  src/metrics/step_metrics.cc
  src/metrics/metric_names.cc
  src/metrics/positioning.cc
  src/metrics/vector_step.cc
  src/metrics/streaming.cc
  src/metrics/run_metrics.cc
  src/metrics/null_reasons.cc
  src/metrics/baseline.cc
  src/common/progress.cc
  src/common/allocator.cc
)
target_include_directories(ftlab_math PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(ftlab_math PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)
target_compile_options(ftlab_math PRIVATE -Wall -Wextra)

# The phase kinds and the operations' parts: one folder each under src/ops/ (ops/registry.cc
# lists them).
file(GLOB FTLAB_OPS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/ops/*/*.cc)

# Everything that touches MuJoCo, files or scenarios.
add_library(ftlab_lib STATIC
  src/io/atomic_file.cc
  src/io/run_folder.cc
  src/io/output_path.cc
  src/io/input_file.cc
  src/orientation/orientation_json.cc
  src/io/timeseries_writer.cc
  src/schema/yaml_reader.cc
  src/schema/overrides.cc
  src/schema/key_spec.cc
  src/ops/registry.cc
  src/ops/phase_kind.cc
  src/ops/targets.cc
  ${FTLAB_OPS_SOURCES}
  src/scenario/scenario_keys.cc
  src/scenario/scenario.cc
  src/scenario/read_phase.cc
  src/scenario/read_plant.cc
  src/scenario/run_plan.cc
  src/scenario/law_library.cc
  src/model/mujoco_errors.cc
  src/model/contact_probe.cc
  src/model/arm_model.cc
  src/model/arm_state.cc
  src/sim/session.cc
  src/sim/law_watchdog.cc
  src/sim/contact_stage.cc
  src/sim/physics_recorder.cc
  src/sim/feedback.cc
  src/sim/loads.cc
  src/sim/drive_stage.cc
  src/sim/faults.cc
  src/sim/tasks.cc
  src/sim/timeseries_log.cc
  src/sim/runner.cc
  src/sim/batch.cc
  src/sim/isolation.cc
  src/common/interrupt.cc
  src/common/version.cc
  src/tune/tune.cc
  src/study/study.cc
  src/study/study_read.cc
  src/study/study_keys.cc
  src/ik/ik_solver.cc
  src/ik/ik_json.cc
  src/plan/program.cc
)
target_include_directories(ftlab_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(ftlab_lib PUBLIC ftlab_math ${CMAKE_DL_LIBS} mujoco::mujoco Ceres::ceres Eigen3::Eigen yaml-cpp
                                       nlohmann_json::nlohmann_json Threads::Threads OpenSSL::Crypto)
target_compile_definitions(ftlab_lib PRIVATE FTLAB_VERSION="${PROJECT_VERSION}")
target_compile_options(ftlab_lib PRIVATE -Wall -Wextra)

# Offscreen rendering (OSMesa only: MuJoCo's GL loader tries EGL first and fails with both).
add_library(ftlab_render STATIC src/render/renderer.cc src/render/video.cc src/render/replay.cc
            src/render/overlays.cc src/render/framing.cc)
target_include_directories(ftlab_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(ftlab_render PUBLIC ftlab_lib PkgConfig::OSMESA Threads::Threads)
target_compile_options(ftlab_render PRIVATE -Wall -Wextra)

# The command layer: one library function per command, with checked options and a typed
# result, which the CLI and the Python module both call.
add_library(ftlab_commands STATIC src/commands/ik_command.cc src/commands/orient_command.cc
            src/commands/check_command.cc src/commands/sweep_command.cc
            src/commands/render_command.cc src/commands/plot_script.cc
            src/commands/study_command.cc src/commands/tune_command.cc
            src/commands/run_command.cc)
target_include_directories(ftlab_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(ftlab_commands PUBLIC ftlab_render)
target_compile_definitions(ftlab_commands PRIVATE FTLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(ftlab_commands PRIVATE -Wall -Wextra)

# The CLI: main.cc dispatches to one file per command.
add_executable(ftlab src/app/main.cc src/app/cli_util.cc src/app/run_command.cc
               src/app/render_command.cc src/app/validate_command.cc src/app/orient_command.cc
               src/app/ik_command.cc src/app/check_command.cc src/app/sweep_command.cc
               src/app/study_command.cc src/app/tune_command.cc)
target_include_directories(ftlab PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(ftlab PRIVATE ftlab_commands CLI11::CLI11)
target_compile_definitions(ftlab PRIVATE FTLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(ftlab PRIVATE -Wall -Wextra)

# The declarations behind the manual's reference (scripts/make_reference.py).
add_executable(ftlab_reference src/app/reference.cc)
target_link_libraries(ftlab_reference PRIVATE ftlab_lib)
target_compile_options(ftlab_reference PRIVATE -Wall -Wextra)

# Benchmarks (run by hand; see README): the IK on the TRAC-IK protocol beside orocos KDL.
option(FTLAB_BUILD_BENCH "Build the benchmarks" ON)
if(FTLAB_BUILD_BENCH)
  find_package(orocos_kdl REQUIRED)
  add_executable(ftlab_bench_ik bench/ik_bench.cc)
  target_include_directories(ftlab_bench_ik PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(ftlab_bench_ik PRIVATE ftlab_lib CLI11::CLI11 ${orocos_kdl_LIBRARIES})
  add_executable(ftlab_bench_friction bench/friction_bench.cc)
  target_link_libraries(ftlab_bench_friction PRIVATE ftlab_lib)
  add_executable(ftlab_bench_loop bench/loop_bench.cc)
  target_link_libraries(ftlab_bench_loop PRIVATE ftlab_lib)
  add_executable(ftlab_bench_sweep bench/sweep_bench.cc)
  target_link_libraries(ftlab_bench_sweep PRIVATE ftlab_lib)
  add_executable(ftlab_bench_isolation bench/isolation_bench.cc)
  target_link_libraries(ftlab_bench_isolation PRIVATE ftlab_lib)
  add_executable(ftlab_bench_render bench/render_bench.cc)
  target_link_libraries(ftlab_bench_render PRIVATE ftlab_render CLI11::CLI11)
  # The C++ constant law beside which bench/python_law_bench.py measures a Python law's cost.
  add_library(ftlab_bench_const MODULE bench/const_law.cc)
  target_include_directories(ftlab_bench_const PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(ftlab_bench_const PRIVATE Eigen3::Eigen)
  set_target_properties(ftlab_bench_const PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/laws)
endif()

# The Python package: build/python/ftlab (PYTHONPATH=build/python; README "Python").
if(FTLAB_BUILD_PYTHON)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)  # Debian's, with numpy (not a pyenv one first on PATH)
  endif()
  find_package(Python 3 COMPONENTS Interpreter Development.Module REQUIRED)
  find_package(pybind11 CONFIG REQUIRED)
  pybind11_add_module(_ftlab src/python/module.cc src/python/laws.cc src/python/commands.cc)
  target_include_directories(_ftlab PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(_ftlab PRIVATE ftlab_commands)
  target_compile_definitions(_ftlab PRIVATE FTLAB_BUILD_LAW_DIR="${CMAKE_BINARY_DIR}/laws")
  target_compile_options(_ftlab PRIVATE -Wall -Wextra)
  set_target_properties(_ftlab PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/ftlab)
  configure_file(python/ftlab/__init__.py ${CMAKE_BINARY_DIR}/python/ftlab/__init__.py COPYONLY)
  add_dependencies(_ftlab ftlab_admittance)
endif()

if(FTLAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# An example users' control law, built as a user would: a shared library against the law
# interface only (headers), loaded by a scenario's `law: {name, library}` (README).
add_library(ftlab_admittance MODULE examples/laws/admittance_law.cc)
target_include_directories(ftlab_admittance PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(ftlab_admittance PRIVATE Eigen3::Eigen)
set_target_properties(ftlab_admittance PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/laws)
add_dependencies(ftlab ftlab_admittance)
