# Small programs showing how to use libtron; each is one source file, built by default.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source ${sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(example_${name} ${source})
  set_target_properties(example_${name} PROPERTIES OUTPUT_NAME ${name})
  target_link_libraries(example_${name} PRIVATE tron::tron)
  target_compile_options(example_${name} PRIVATE ${TRON_WARNINGS})
endforeach()

# Each example must run to completion (exit code 0) as part of the test suite.
if(TRON_BUILD_TESTS)
  foreach(source ${sources})
    get_filename_component(name ${source} NAME_WE)
    add_test(NAME examples.${name} COMMAND example_${name})
    set_tests_properties(examples.${name} PROPERTIES LABELS examples TIMEOUT 60)
  endforeach()
endif()
