# One test binary per layer (tests/<layer>/*_test.cpp), discovered by ctest.
find_package(GTest REQUIRED)
include(GoogleTest)

function(tron_layer_tests layer)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${layer}_tests ${sources})
  target_link_libraries(${layer}_tests PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  target_include_directories(${layer}_tests PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${layer}_tests PRIVATE
    TRON_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TRON_BINARY_DIR="${PROJECT_BINARY_DIR}"
    TRON_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    TRON_CLI="$<TARGET_FILE:tron_cli>"
    TRON_PYTHON="${Python3_EXECUTABLE}")
  target_compile_options(${layer}_tests PRIVATE ${TRON_WARNINGS})
  # Several suites run build/tron: building a test binary builds the CLI too.
  add_dependencies(${layer}_tests tron_cli)
  gtest_discover_tests(${layer}_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${layer})
endfunction()

tron_layer_tests(core tron)
tron_layer_tests(ocp tron)
tron_layer_tests(solvers tron)
tron_layer_tests(io tron tron_io)
tron_layer_tests(experiments tron tron_experiments)
tron_layer_tests(apps tron tron_io)
tron_layer_tests(robustness tron tron_io tron_experiments)

# Layering: no header or source may include from a layer above it.
add_test(NAME layering.include_arrows_point_down
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.sh ${PROJECT_SOURCE_DIR})
