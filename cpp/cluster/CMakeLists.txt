# SPDX-License-Identifier: MIT
# Clustering: SciPy-compatible linkage and threshold cuts (standard library and common only).
file(GLOB XCSRR_CLUSTER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(xcsrr_cluster STATIC ${XCSRR_CLUSTER_SOURCES})
# Included as "cluster/cluster.hpp" (the public API); the other headers are internal.
target_include_directories(xcsrr_cluster PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(xcsrr_cluster PUBLIC xcsrr_common)
target_compile_options(xcsrr_cluster PRIVATE -Wall -Wextra)

if(XCSRR_TESTS)
  file(GLOB XCSRR_CLUSTER_TEST_SOURCES CONFIGURE_DEPENDS
       ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cpp)
  add_executable(xcsrr_cluster_tests ${XCSRR_CLUSTER_TEST_SOURCES})
  target_link_libraries(xcsrr_cluster_tests PRIVATE xcsrr_cluster doctest::doctest)
  target_compile_options(xcsrr_cluster_tests PRIVATE -Wall -Wextra)
  add_test(NAME xcsrr_cluster_tests COMMAND xcsrr_cluster_tests)
endif()
