# Benchmarks: built with the project, never run by ctest. scripts/bench.sh runs them.
find_package(benchmark REQUIRED)
file(GLOB DC_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${DC_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_definitions(${name} PRIVATE DC_SAMPLES_DIR="${CMAKE_SOURCE_DIR}/samples")
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
  if(name STREQUAL "bench_video")  # the host's renderer, through the public header only
    target_link_libraries(${name} PRIVATE dronecine_hostlib benchmark::benchmark)
  else()
    target_link_libraries(${name} PRIVATE dronecine_core benchmark::benchmark)
  endif()
endforeach()
