# All benchmarks in one Google Benchmark binary: build/bench/tron_bench.
find_package(benchmark REQUIRED)
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
if(sources)
  add_executable(tron_bench ${sources})
  target_link_libraries(tron_bench PRIVATE tron tron_io tron_experiments benchmark::benchmark benchmark::benchmark_main)
  target_include_directories(tron_bench PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(tron_bench PRIVATE TRON_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
endif()
