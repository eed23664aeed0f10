# Fuzz targets of tron, a CMake project of their own (libFuzzer needs clang):
#   cmake -S tests/fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ && cmake --build build-fuzz
# or simply `make fuzz FUZZ_SECONDS=N` (tests/fuzz/run.sh). The library sources are compiled
# here again with coverage instrumentation, AddressSanitizer and UndefinedBehaviorSanitizer.
cmake_minimum_required(VERSION 3.18)
project(tron_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "tron's fuzz targets need clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)

get_filename_component(TRON_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
set(TRON_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)

file(GLOB TRON_FUZZ_LIBRARY_SOURCES CONFIGURE_DEPENDS
  ${TRON_ROOT}/src/core/*.cpp ${TRON_ROOT}/src/ocp/*.cpp ${TRON_ROOT}/src/solvers/*.cpp
  ${TRON_ROOT}/src/io/*.cpp)
add_library(tron_fuzz_library STATIC ${TRON_FUZZ_LIBRARY_SOURCES})
target_include_directories(tron_fuzz_library PUBLIC ${TRON_ROOT}/include ${TRON_ROOT}/src/io)
target_link_libraries(tron_fuzz_library PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_options(tron_fuzz_library PUBLIC ${TRON_FUZZ_FLAGS} PRIVATE -fsanitize=fuzzer-no-link)
target_link_options(tron_fuzz_library PUBLIC -fsanitize=address,undefined)

foreach(target linear_problem_fuzzer solve_fuzzer)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE tron_fuzz_library)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer -Wall -Wextra)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
# TRON-iLQR joins the solve target once its implementation is in the tree.
if(EXISTS ${TRON_ROOT}/src/solvers/tron_ilqr.cpp)
  target_compile_definitions(solve_fuzzer PRIVATE TRON_FUZZ_HAVE_TRON_ILQR)
endif()
