# SPDX-License-Identifier: MIT
# Header-only parts every other part may use: the random generator, the value hash and
# the plant-to-renderer scene contract. Includes nothing of the project's.
add_library(xcsrr_common INTERFACE)
target_include_directories(xcsrr_common INTERFACE ${PROJECT_SOURCE_DIR}/cpp)
