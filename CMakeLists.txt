cmake_minimum_required(VERSION 3.25)
project(mixme VERSION 0.1.0 LANGUAGES C CXX)

# Build options, prefixed with the project name.
option(MIXME_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(MIXME_BUILD_BENCH "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(MIXME_WITH_MPI "Build the MPI evaluator (needs Open MPI)" ON)
option(MIXME_WITH_RENDER "Build offscreen rendering (needs OSMesa)" ON)
option(MIXME_BUILD_PYTHON "Build the Python package `import mixme` (needs pybind11-dev, python3-dev)" ON)
option(MIXME_WERROR "Treat compiler warnings of the library, CLI and module as errors (CI)" OFF)
option(MIXME_FUZZ "Build the libFuzzer programs of the file readers (clang only; fuzz/)" OFF)
set(MIXME_SANITIZE "" CACHE STRING
    "Sanitizers for every target, e.g. address,undefined or thread (scripts/test.sh --sanitize, --tsan)")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(MIXME_SANITIZE)
  add_compile_options(-fsanitize=${MIXME_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${MIXME_SANITIZE})
endif()
if(MIXME_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MIXME_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage for libFuzzer plus ASan + UBSan in every library the fuzzers link.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(mujoco REQUIRED)
find_package(fmt REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nanoflann REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(hwy REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(PkgConfig REQUIRED)
find_package(ZLIB REQUIRED)
include(GNUInstallDirs)

if(MIXME_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
  if(NOT MPI_CXX_FOUND)
    message(WARNING "MPI not found: building without the MPI evaluator")
    set(MIXME_WITH_MPI OFF)
  endif()
endif()
if(MIXME_WITH_RENDER)
  pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
  if(NOT OSMESA_FOUND)
    message(WARNING "OSMesa not found: building without offscreen rendering")
    set(MIXME_WITH_RENDER OFF)
  endif()
endif()

include(cmake/MixmeComponent.cmake)

# One static library per folder of src/mixme; every .cc in the folder belongs to it.
# Dependencies follow the architecture (docs/ARCHITECTURE.md).
mixme_component(core      DEPS fmt::fmt Threads::Threads)
mixme_component(archive   DEPS mixme_core nanoflann::nanoflann)
mixme_component(variation DEPS mixme_core)
mixme_component(emitter   DEPS mixme_archive mixme_variation)
mixme_component(algorithm DEPS mixme_emitter mixme_archive)
mixme_component(benchmarks DEPS mixme_core)
# Their AVX-512 copies must not fuse a*b+c (AVX-512F has FMA): bit-identical on every CPU.
target_compile_options(mixme_variation PRIVATE -ffp-contract=off)
target_compile_options(mixme_benchmarks PRIVATE -ffp-contract=off)
mixme_component(robots    DEPS mixme_core mujoco::mujoco)
# TeamPolicy gathers observations by the robots' AgentView (robots/observation.h) from
# mjModel/mjData fields (MuJoCo's headers, through mixme_robots).
mixme_component(policy    DEPS mixme_core mixme_robots hwy::hwy)
# The gradient kernels' Adam step must not fuse a*b+c either (their GEMM asks for FMA itself).
set_source_files_properties(src/mixme/policy/grad_kernels.cc PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
set(_rollout_deps mixme_robots mixme_policy Threads::Threads)
set(_rollout_defs "")
if(MIXME_WITH_MPI)
  list(APPEND _rollout_deps MPI::MPI_CXX)
  set(_rollout_defs MIXME_WITH_MPI=1)
endif()
mixme_component(rollout   DEPS ${_rollout_deps} DEFINES ${_rollout_defs})
if(NOT MIXME_WITH_MPI)
  mixme_exclude_sources(rollout "mpi_")
endif()
# The particle world (simple_spread): its own world and evaluator; the MLPs of policy/ and
# the reset-state and episode-result types of rollout/.
mixme_component(particles DEPS mixme_core mixme_policy mixme_rollout Threads::Threads)
# PGA-ME's replay buffer, TD3 critic and policy-gradient variation (the GradientLearner of
# variation/gradient_learner.h), on the differentiable MLPs of policy/.
mixme_component(pga       DEPS mixme_policy mixme_variation)
mixme_component(experiment DEPS mixme_algorithm mixme_benchmarks mixme_rollout mixme_particles mixme_pga
                yaml-cpp fmt::fmt hdf5::hdf5_cpp hdf5::hdf5 nlohmann_json::nlohmann_json)
# build_commit(): the source tree's git commit, refreshed at every build.
set(_commit_cc ${PROJECT_BINARY_DIR}/generated/build_commit.cc)
add_custom_target(mixme_build_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${_commit_cc}
          -P ${PROJECT_SOURCE_DIR}/cmake/GitCommit.cmake
  BYPRODUCTS ${_commit_cc}
  COMMENT "Recording the git commit")
target_sources(mixme_experiment PRIVATE ${_commit_cc})
add_dependencies(mixme_experiment mixme_build_commit)
# Campaigns of runs: study plans, their units, SLURM scripts and commits, sweeps.
mixme_component(study     DEPS mixme_experiment)
if(MIXME_WITH_RENDER)
  mixme_component(render DEPS mixme_experiment PkgConfig::OSMESA
                  DEFINES MIXME_WITH_RENDER=1)
endif()

# The archive explorer (mixme view): replays and the self-contained HTML page (cmake/MixmeView.cmake).
mixme_component(view DEPS mixme_study ZLIB::ZLIB)
include(cmake/MixmeView.cmake)

# The umbrella target others link: mixme::mixme.
add_library(mixme INTERFACE)
target_link_libraries(mixme INTERFACE mixme_experiment mixme_study mixme_view)
if(MIXME_WITH_RENDER)
  target_link_libraries(mixme INTERFACE mixme_render)  # a plain name, so the export namespaces it
endif()
add_library(mixme::mixme ALIAS mixme)

# The command-line tool.
file(GLOB _cli_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/mixme/cli/*.cc)
add_executable(mixme_cli ${_cli_sources})
set_target_properties(mixme_cli PROPERTIES OUTPUT_NAME mixme RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(mixme_cli PRIVATE mixme::mixme CLI11::CLI11)
target_compile_options(mixme_cli PRIVATE -Wall -Wextra $<$<BOOL:${MIXME_WERROR}>:-Werror>)
target_compile_definitions(mixme_cli PRIVATE MIXME_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(MIXME_BUILD_PYTHON)
  include(cmake/MixmePython.cmake)
endif()

install(TARGETS mixme_cli RUNTIME DESTINATION bin)
include(cmake/MixmePackage.cmake)
install(DIRECTORY models/ DESTINATION share/mixme/models)
install(DIRECTORY configs/ DESTINATION share/mixme/configs)
install(DIRECTORY python/ DESTINATION share/mixme/python)

if(MIXME_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MIXME_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(MIXME_FUZZ)
  add_subdirectory(fuzz)
endif()
