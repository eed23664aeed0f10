cmake_minimum_required(VERSION 3.18)
project(tron VERSION 0.1.0 DESCRIPTION "Trajectory optimisation with non-smooth costs" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TRON_BUILD_TESTS "Build the test suite" ON)
option(TRON_BUILD_BENCHMARKS "Build the Google Benchmark suite" ON)
option(TRON_BUILD_PYTHON "Build the Python module" ON)
set(TRON_SANITIZE "" CACHE STRING "Comma-separated sanitizers, e.g. address,undefined")
# Code for the CPU of the building machine (-march=native: AVX2 and FMA where present), which
# the small fixed-size Eigen products of the iLQR passes vectorise better with (one satellite
# iLQR iteration: 0.58 M instead of 0.76 M instructions, docs/benchmarks.md "One iLQR
# iteration"). OFF by default for now: with it one test that compares the same functor
# evaluated by two code paths bit for bit (ocp AutoDiffDynamics.StepMatchesTheFunctorOnDoubles)
# differs in the last bit under FMA contraction, and GCC 12 needs -Wno-array-bounds (below).
# Code compiled with and without it must not be mixed (Eigen's alignment of fixed-size members
# depends on the instruction set): it applies to every target of this build and is exported
# to users of the installed library. AVX-512 only with TRON_NATIVE_AVX512 (no measurable gain
# over AVX2 on these blocks, GCC 12 warns in Eigen's AVX-512 kernels, valgrind cannot run it).
option(TRON_NATIVE_ARCH "Compile for the building machine's CPU (-march=native)" OFF)
option(TRON_NATIVE_AVX512 "With TRON_NATIVE_ARCH: also use AVX-512 where the CPU has it" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

set(TRON_WARNINGS -Wall -Wextra -Wpedantic -Wshadow)
set(TRON_ARCH_FLAGS "")
if(TRON_NATIVE_ARCH)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native TRON_COMPILER_HAS_MARCH_NATIVE)
  if(TRON_COMPILER_HAS_MARCH_NATIVE)
    set(TRON_ARCH_FLAGS -march=native)
    if(NOT TRON_NATIVE_AVX512)
      check_cxx_compiler_flag("-march=native -mno-avx512f" TRON_COMPILER_HAS_MNO_AVX512F)
      if(TRON_COMPILER_HAS_MNO_AVX512F)
        list(APPEND TRON_ARCH_FLAGS -mno-avx512f)
      endif()
    endif()
    add_compile_options(${TRON_ARCH_FLAGS})
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      # With 32-byte AVX packets GCC's -Warray-bounds (12.2) flags Eigen's assignment of a
      # fixed 2- or 3-vector to a dynamic one (x0 = Eigen::Vector3d(...), VectorXd(v3), a
      # Ref<VectorXd> = Vector2d): the packet path it sees is guarded by the runtime size and
      # never taken. The portable build (TRON_NATIVE_ARCH=OFF) keeps the warning, and
      # AddressSanitizer (make check-sanitize) checks bounds at run time.
      list(APPEND TRON_WARNINGS -Wno-array-bounds)
    endif()
  else()
    message(WARNING "TRON_NATIVE_ARCH: the compiler does not accept -march=native; building for its default target")
  endif()
endif()
message(STATUS "tron: TRON_NATIVE_ARCH=${TRON_NATIVE_ARCH}, architecture flags: '${TRON_ARCH_FLAGS}'")
if(TRON_SANITIZE)
  add_compile_options(-fsanitize=${TRON_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${TRON_SANITIZE})
endif()

# The library: core, ocp and solvers layers. Sources are globbed per layer so that adding a
# concept means adding its files only.
file(GLOB TRON_SOURCES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/src/core/*.cpp
  ${PROJECT_SOURCE_DIR}/src/ocp/*.cpp
  ${PROJECT_SOURCE_DIR}/src/solvers/*.cpp)
add_library(tron ${TRON_SOURCES})
add_library(tron::tron ALIAS tron)
target_include_directories(tron PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(tron PUBLIC Eigen3::Eigen)
if(TRON_ARCH_FLAGS)
  target_compile_options(tron INTERFACE $<INSTALL_INTERFACE:${TRON_ARCH_FLAGS}>)
endif()
target_compile_options(tron PRIVATE ${TRON_WARNINGS})

# File formats (JSON): the only library code that sees nlohmann-json.
file(GLOB TRON_IO_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/io/*.cpp)
add_library(tron_io ${TRON_IO_SOURCES})
add_library(tron::io ALIAS tron_io)
target_link_libraries(tron_io PUBLIC tron PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(tron_io PRIVATE ${TRON_WARNINGS})

# The paper's tasks, built on the public API only.
file(GLOB TRON_EXPERIMENT_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/experiments/*.cpp)
add_library(tron_experiments ${TRON_EXPERIMENT_SOURCES})
target_include_directories(tron_experiments PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tron_experiments PUBLIC tron tron_io nlohmann_json::nlohmann_json)
target_compile_definitions(tron_experiments PUBLIC
  TRON_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TRON_PYTHON="${Python3_EXECUTABLE}")
target_compile_options(tron_experiments PRIVATE ${TRON_WARNINGS})

# The command-line tool, at the fixed path build/tron.
file(GLOB TRON_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/*.cpp)
add_executable(tron_cli ${TRON_APP_SOURCES})
set_target_properties(tron_cli PROPERTIES OUTPUT_NAME tron RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(tron_cli PRIVATE tron tron_io tron_experiments CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(tron_cli PRIVATE ${TRON_WARNINGS})

if(TRON_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(EXISTS ${PROJECT_SOURCE_DIR}/examples/CMakeLists.txt)
  add_subdirectory(examples)
endif()
if(TRON_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(TRON_BUILD_PYTHON AND EXISTS ${PROJECT_SOURCE_DIR}/python/CMakeLists.txt)
  add_subdirectory(python)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS tron tron_io EXPORT tronTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/tron DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS tron_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT tronTargets NAMESPACE tron:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tron)
file(WRITE ${PROJECT_BINARY_DIR}/tronConfig.cmake.in
  "@PACKAGE_INIT@\ninclude(CMakeFindDependencyMacro)\nfind_dependency(Eigen3 3.4 NO_MODULE)\nfind_dependency(nlohmann_json 3)\ninclude(\"\${CMAKE_CURRENT_LIST_DIR}/tronTargets.cmake\")\n")
configure_package_config_file(${PROJECT_BINARY_DIR}/tronConfig.cmake.in
  ${PROJECT_BINARY_DIR}/tronConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tron)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/tronConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/tronConfig.cmake ${PROJECT_BINARY_DIR}/tronConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tron)
