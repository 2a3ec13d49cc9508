# deal.II-style tests: NAME.cc or NAME.prm plus NAME[.mpirun=N].output, compared by numdiff.
set(TEST_LIBRARIES grainshear_lib)
set(TEST_TARGET grainshear)
set(TEST_TIME_LIMIT 600)
include_directories(${CMAKE_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR})
# Tests that drive the executable itself (exit codes, messages) find it here.
add_definitions(-DGRAINSHEAR_EXECUTABLE="${CMAKE_BINARY_DIR}/grainshear"
                -DGRAINSHEAR_BINARY_DIR="${CMAKE_BINARY_DIR}"
                -DGRAINSHEAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
deal_ii_pickup_tests()
