# SPDX-License-Identifier: MIT
# The learner's unit tests (doctest), one file per core file.
find_path(DOCTEST_INCLUDE_DIR doctest/doctest.h REQUIRED)
file(GLOB XCSRR_CORE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(xcsrr_core_tests ${XCSRR_CORE_TEST_SOURCES})
target_include_directories(xcsrr_core_tests PRIVATE ${DOCTEST_INCLUDE_DIR})
target_link_libraries(xcsrr_core_tests PRIVATE xcsrr_core)
add_test(NAME xcsrr_core_tests COMMAND xcsrr_core_tests)
