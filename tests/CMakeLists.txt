find_package(GTest REQUIRED)
include(GoogleTest)
canyon_test(common)
canyon_test(gnss)
canyon_test(solution)
canyon_test(eval)
# CLI contract tests drive the built executable.
file(GLOB cli_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(test_cli ${cli_srcs})
target_link_libraries(test_cli PRIVATE canyon::common GTest::gtest GTest::gtest_main)
target_compile_definitions(test_cli PRIVATE CANYON_EXE="$<TARGET_FILE:canyon>"
  CANYON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_cli canyon)
gtest_discover_tests(test_cli DISCOVERY_TIMEOUT 60)
