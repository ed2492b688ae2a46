# canyon_module(NAME DEPS dep1 dep2 ...)
# Builds src/NAME/*.cpp into the static library canyon_NAME. Sources are globbed so that a
# new file in a module needs no edit here; headers are included as "NAME/file.h".
set(CANYON_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
    -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual)

function(canyon_module name)
  cmake_parse_arguments(M "" "" "DEPS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  if(NOT srcs)  # a module still being written: keep the target so dependants configure
    set(srcs ${PROJECT_SOURCE_DIR}/cmake/empty.cpp)
  endif()
  add_library(canyon_${name} STATIC ${srcs})
  target_include_directories(canyon_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(canyon_${name} PRIVATE ${CANYON_WARNINGS})
  target_link_libraries(canyon_${name} PUBLIC ${M_DEPS})
  add_library(canyon::${name} ALIAS canyon_${name})
endfunction()

# canyon_test(MODULE) : one GoogleTest executable per module from tests/MODULE/*.cpp
function(canyon_test name)
  cmake_parse_arguments(T "" "" "DEPS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  add_executable(test_${name} ${srcs})
  target_compile_options(test_${name} PRIVATE ${CANYON_WARNINGS})
  target_link_libraries(test_${name} PRIVATE canyon_${name} ${T_DEPS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_${name} PRIVATE
    CANYON_SOURCE_DIR="${PROJECT_SOURCE_DIR}" CANYON_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "CANYON_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()
