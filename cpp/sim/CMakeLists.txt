# SPDX-License-Identifier: MIT
# The ODE plants: the torso and the ball-screw rig, their disturbances and scenes.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET GLOBAL ode)
file(GLOB XCSRR_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(xcsrr_sim STATIC ${XCSRR_SIM_SOURCES})
target_link_libraries(xcsrr_sim PUBLIC xcsrr_common PkgConfig::ODE)
target_compile_definitions(xcsrr_sim PUBLIC XCSRR_WITH_SIM=1 dDOUBLE)
target_compile_options(xcsrr_sim PRIVATE -Wall -Wextra)
