# SPDX-License-Identifier: MIT
# The learner: the classifier system (no Python, no ODE), on the clustering and common.
file(GLOB XCSRR_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(xcsrr_core STATIC ${XCSRR_CORE_SOURCES})
target_include_directories(xcsrr_core PUBLIC ${PROJECT_SOURCE_DIR}/cpp)
target_link_libraries(xcsrr_core PUBLIC xcsrr_common xcsrr_cluster Eigen3::Eigen)
target_compile_options(xcsrr_core PRIVATE -Wall -Wextra)

if(XCSRR_TESTS)
  add_subdirectory(tests)
endif()
