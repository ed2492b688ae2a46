# libFuzzer targets (configure with CC=clang CXX=clang++ -DCANYON_BUILD_FUZZ=ON).
# Each fuzz/fuzz_*.cpp defines LLVMFuzzerTestOneInput and becomes one executable.
file(GLOB fuzz_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src ${fuzz_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined -g)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE canyon::gnss canyon::solution)
endforeach()
