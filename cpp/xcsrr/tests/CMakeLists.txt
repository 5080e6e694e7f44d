# SPDX-License-Identifier: MIT
# The learner's unit tests (doctest), one file per core file.
file(GLOB XCSRR_CORE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(xcsrr_core_tests ${XCSRR_CORE_TEST_SOURCES})
target_link_libraries(xcsrr_core_tests PRIVATE xcsrr_core doctest::doctest)
# -Wno-array-bounds: GCC 12 false positives inside Eigen's SSE code.
target_compile_options(xcsrr_core_tests PRIVATE -Wall -Wextra -Wno-array-bounds)
add_test(NAME xcsrr_core_tests COMMAND xcsrr_core_tests)
