# GrainShear: grain-level pressure-shear plate impact on deal.II 9.4.
cmake_minimum_required(VERSION 3.13.4)

find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} /usr/share/cmake/deal.II)
if(NOT DEAL_II_WITH_MPI OR NOT DEAL_II_WITH_P4EST)
  message(FATAL_ERROR "GrainShear needs deal.II configured with MPI and p4est.")
endif()

# An explicit build type keeps test outputs and timings comparable.
if(NOT CMAKE_BUILD_TYPE MATCHES "^(Release|Debug)$")
  message(FATAL_ERROR
    "Set CMAKE_BUILD_TYPE explicitly to Release or Debug (got '${CMAKE_BUILD_TYPE}').")
endif()

deal_ii_initialize_cached_variables()
project(grainshear VERSION 0.3.0 LANGUAGES CXX)

# The revision goes into the histories' first line (with the parameters'
# hash), so a result file says which code made it.
execute_process(COMMAND git describe --always --dirty --abbrev=12
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  OUTPUT_VARIABLE GRAINSHEAR_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE
  ERROR_QUIET)
if(NOT GRAINSHEAR_REVISION)
  set(GRAINSHEAR_REVISION "unknown")
endif()

# One library holding every layer; main.cc is only the command-line driver.
file(GLOB_RECURSE GRAINSHEAR_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/source/*/*.cc)
add_library(grainshear_lib SHARED ${GRAINSHEAR_SOURCES})
target_include_directories(grainshear_lib PUBLIC ${CMAKE_SOURCE_DIR}/include)
deal_ii_setup_target(grainshear_lib)
# std::sqrt and friends need not set errno (nothing reads it): the
# lane-parallel kernels (materials/lanes.h) then compile to vector
# instructions. No contraction into fused multiply-adds: the AVX2 and
# AVX-512 clones of those kernels then round as the baseline x86-64 code
# (the scalar kernel) does, so the two kernels agree to 1e-15
# (tests/bulk_kernel_simd_vs_scalar). Neither flag is -ffast-math: results
# of the baseline code are unchanged.
target_compile_options(grainshear_lib PRIVATE -fno-math-errno -ffp-contract=off)

add_executable(grainshear ${CMAKE_SOURCE_DIR}/source/main.cc)
target_compile_definitions(grainshear PRIVATE
  GRAINSHEAR_VERSION="${PROJECT_VERSION}"
  GRAINSHEAR_REVISION="${GRAINSHEAR_REVISION}")
target_link_libraries(grainshear grainshear_lib)
deal_ii_setup_target(grainshear)

# Benchmarks and drivers live in contrib/ (not tests: they print figures).
add_subdirectory(contrib)

enable_testing()
add_subdirectory(tests)
