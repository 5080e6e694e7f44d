# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.18)
project(xcsrr VERSION 0.1.0 LANGUAGES C CXX)

option(XCSRR_WITH_SIM "Build the ODE plants and the agent-plant loop" ON)
# Off by default when the simulation is off, so -DXCSRR_WITH_SIM=OFF builds the learner alone.
option(XCSRR_WITH_RENDER "Build the OSMesa renderer" ${XCSRR_WITH_SIM})
option(XCSRR_BENCH "Build the standalone benchmark binary" ON)
option(XCSRR_TESTS "Build the C++ unit tests (doctest; run by ctest)" OFF)
if(SKBUILD)
  set(XCSRR_PYTHON_DEFAULT ON)
else()
  set(XCSRR_PYTHON_DEFAULT OFF)
endif()
option(XCSRR_PYTHON "Build the nanobind extension module" ${XCSRR_PYTHON_DEFAULT})
# For profiles of the extension (bench/profile_gym.py): its symbols kept (nanobind strips
# them at link in Release) and the debug information of every part; the same code.
option(XCSRR_SYMBOLS "Keep the extension's symbols and add -g (profiling builds)" OFF)
if(XCSRR_SYMBOLS)
  add_compile_options(-g)
  set(XCSRR_NB_STRIP NOSTRIP)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()
# Bit-for-bit reproducibility: no fused multiply-add contraction, no -march=native.
add_compile_options(-ffp-contract=off -fno-fast-math)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
if(XCSRR_TESTS)
  enable_testing()
  find_package(doctest REQUIRED)
endif()

# Header-only parts shared by all others (random generator, hash, scene contract).
add_subdirectory(cpp/common)

# Clustering: its own library (cpp/cluster/CMakeLists.txt).
add_subdirectory(cpp/cluster)

# The learner: the classifier system (cpp/xcsrr/CMakeLists.txt).
add_subdirectory(cpp/xcsrr)

# The ODE plants (xcsrr_sim) and the agent-plant loop (xcsrr_loop).
if(XCSRR_WITH_SIM)
  add_subdirectory(cpp/sim)
  add_subdirectory(cpp/loop)
endif()

# The OSMesa renderer of scenes (xcsrr_render).
if(XCSRR_WITH_RENDER)
  add_subdirectory(cpp/render)
endif()

if(XCSRR_PYTHON)
  find_package(Python 3.9 COMPONENTS Interpreter Development.Module REQUIRED)
  if(NOT SKBUILD)
    execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                    OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT)
  endif()
  find_package(nanobind CONFIG REQUIRED)
  # Bindings of the learner in cpp/bindings, of each other part in cpp/bindings/<part>.
  set(XCSRR_BIND_DIR ${CMAKE_CURRENT_SOURCE_DIR}/cpp/bindings)
  file(GLOB XCSRR_BIND_SOURCES CONFIGURE_DEPENDS ${XCSRR_BIND_DIR}/*.cpp)
  set(XCSRR_BIND_LIBS xcsrr_core)
  if(XCSRR_WITH_SIM)
    file(GLOB XCSRR_BIND_PART_SOURCES CONFIGURE_DEPENDS ${XCSRR_BIND_DIR}/sim/*.cpp
         ${XCSRR_BIND_DIR}/loop/*.cpp)
    list(APPEND XCSRR_BIND_SOURCES ${XCSRR_BIND_PART_SOURCES})
    list(APPEND XCSRR_BIND_LIBS xcsrr_sim xcsrr_loop)
  endif()
  nanobind_add_module(_core NB_STATIC ${XCSRR_NB_STRIP} ${XCSRR_BIND_SOURCES})
  target_include_directories(_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cpp)
  target_link_libraries(_core PRIVATE ${XCSRR_BIND_LIBS})
  if(XCSRR_WITH_RENDER)
    target_compile_definitions(_core PRIVATE XCSRR_WITH_RENDER=1)
  endif()
  install(TARGETS _core LIBRARY DESTINATION xcsrr)
  # Type stubs generated from the compiled module.
  nanobind_add_stub(_core_stub MODULE _core OUTPUT _core.pyi MARKER_FILE py.typed
                    PYTHON_PATH $<TARGET_FILE_DIR:_core> DEPENDS _core)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/_core.pyi ${CMAKE_CURRENT_BINARY_DIR}/py.typed
          DESTINATION xcsrr)
  # The renderer is a module of its own, so that the learner imports without loading
  # OSMesa (and its LLVM): xcsrr.render loads it on first use.
  if(XCSRR_WITH_RENDER)
    file(GLOB XCSRR_BIND_RENDER_SOURCES CONFIGURE_DEPENDS ${XCSRR_BIND_DIR}/render/*.cpp)
    nanobind_add_module(_render NB_STATIC ${XCSRR_NB_STRIP} ${XCSRR_BIND_RENDER_SOURCES})
    target_include_directories(_render PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cpp)
    target_link_libraries(_render PRIVATE xcsrr_render)
    install(TARGETS _render LIBRARY DESTINATION xcsrr)
    nanobind_add_stub(_render_stub MODULE _render OUTPUT _render.pyi
                      PYTHON_PATH $<TARGET_FILE_DIR:_render> DEPENDS _render)
    install(FILES ${CMAKE_CURRENT_BINARY_DIR}/_render.pyi DESTINATION xcsrr)
  endif()
endif()

if(XCSRR_BENCH)
  add_executable(xcsrr_bench ${CMAKE_CURRENT_SOURCE_DIR}/bench/xcsrr_bench.cpp)
  target_link_libraries(xcsrr_bench PRIVATE xcsrr_core)
  if(XCSRR_WITH_SIM)
    target_link_libraries(xcsrr_bench PRIVATE xcsrr_sim)
  endif()
  if(SKBUILD)
    install(TARGETS xcsrr_bench RUNTIME DESTINATION xcsrr/bin)
  endif()
endif()
