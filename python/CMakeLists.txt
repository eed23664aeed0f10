# The `tron` Python module (pybind11): the package is assembled in build/python/tron/ (the
# pure-Python files copied from python/tron/, the extension built there as tron/_tron*.so), so
# that PYTHONPATH=build/python makes `import tron` work without installing anything.
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

set(TRON_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/tron)

file(GLOB TRON_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(tron_python MODULE NO_EXTRAS ${TRON_PYTHON_SOURCES})
set_target_properties(tron_python PROPERTIES
  OUTPUT_NAME _tron
  LIBRARY_OUTPUT_DIRECTORY ${TRON_PYTHON_PACKAGE_DIR})
target_include_directories(tron_python PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(tron_python PRIVATE tron tron_io tron_experiments ${CMAKE_DL_LIBS})
target_compile_options(tron_python PRIVATE ${TRON_WARNINGS})

# The pure-Python part of the package (and the C++ text tron.symbolic pastes into generated
# models), copied on every build when it changed.
file(GLOB TRON_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tron/*.py
  ${CMAKE_CURRENT_SOURCE_DIR}/tron/*.inc)
set(copied)
foreach(file ${TRON_PYTHON_FILES})
  get_filename_component(name ${file} NAME)
  add_custom_command(OUTPUT ${TRON_PYTHON_PACKAGE_DIR}/${name}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${TRON_PYTHON_PACKAGE_DIR}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${file} ${TRON_PYTHON_PACKAGE_DIR}/${name}
    DEPENDS ${file} COMMENT "Copying tron/${name}" VERBATIM)
  list(APPEND copied ${TRON_PYTHON_PACKAGE_DIR}/${name})
endforeach()
add_custom_target(tron_python_files ALL DEPENDS ${copied})
add_dependencies(tron_python tron_python_files)

# `cmake --install` of the package, when TRON_PYTHON_INSTALL_DIR names a site-packages
# directory (pip install . is the usual way: pyproject.toml).
set(TRON_PYTHON_INSTALL_DIR "" CACHE PATH "Where cmake --install puts the package tron (empty: not installed)")
if(TRON_PYTHON_INSTALL_DIR)
  install(TARGETS tron_python LIBRARY DESTINATION ${TRON_PYTHON_INSTALL_DIR}/tron)
  install(FILES ${TRON_PYTHON_FILES} DESTINATION ${TRON_PYTHON_INSTALL_DIR}/tron)
endif()

# The pytest suite, run by ctest (and so by `make test`). pytest's exit code 5 (no tests
# collected) is non-zero and so counts as a failure, as it should.
if(TRON_BUILD_TESTS)
  add_test(NAME python.pytest
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
    WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  # tron.symbolic's libraries compiled by the tests and the docs' examples are cached in the
  # build tree (a second run loads them; the cache tests use their own directories).
  set_tests_properties(python.pytest PROPERTIES
    LABELS python
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;TRON_CLI=$<TARGET_FILE:tron_cli>;TRON_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1;TRON_CACHE_DIR=${PROJECT_BINARY_DIR}/symbolic-cache")
  # `pip install .` into a fresh virtual environment, then `import tron` from elsewhere
  # (python/tests/check_install.py); the extension is taken from this build tree.
  add_test(NAME python.install
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_install.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(python.install PROPERTIES
    LABELS "python;install"
    ENVIRONMENT "TRON_CMAKE_BUILD_DIR=${PROJECT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1")
endif()
