# Google Benchmark micro-benchmarks: bench/*.cpp, one executable each.
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${bench_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE canyon::gnss canyon::solution canyon::vision benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE CANYON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
