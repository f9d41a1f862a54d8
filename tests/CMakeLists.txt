file(GLOB BELTLAB_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp)
add_executable(beltlab_tests ${BELTLAB_TEST_SOURCES})
target_link_libraries(beltlab_tests PRIVATE beltlab_fullmodel beltlab_scenes beltlab_conveyor
  beltlab_evaluation beltlab_calibration beltlab_baselines beltlab_studies
  beltlab_batch beltlab_stability beltlab_rom beltlab_sampling beltlab_designer Catch2::Catch2)
target_compile_definitions(beltlab_tests PRIVATE BELTLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  BELTLAB_BINARY="$<TARGET_FILE:beltlab>")
add_dependencies(beltlab_tests beltlab)
include(Catch)
# Every test is given the cores its runs use, so that `ctest -j N` never puts more compute threads
# than cores on the machine: an OpenMP team whose threads share a core with another process's
# team waits at each barrier for a thread the scheduler has parked (libgomp spins before it
# sleeps), and a two-thread DEM run beside another one ran 6 times slower than alone (a repose
# test: 14 s alone, 82 s beside one, beyond the 900 s timeout on a loaded 2-core machine).
# Tests tagged [two_cores] run two OpenMP threads or two MPI ranks and take two of ctest's slots;
# every other test runs its OpenMP runs on one thread (OMP_NUM_THREADS, which the default
# --threads of the library and the command line follow) in one slot.
catch_discover_tests(beltlab_tests TEST_SPEC "~[two_cores]" TEST_LIST BELTLAB_ONE_CORE_TESTS
  PROPERTIES TIMEOUT 900 PROCESSORS 1 ENVIRONMENT OMP_NUM_THREADS=1)
catch_discover_tests(beltlab_tests TEST_SPEC "[two_cores]" TEST_LIST BELTLAB_TWO_CORE_TESTS
  PROPERTIES TIMEOUT 900 PROCESSORS 2 ENVIRONMENT OMP_NUM_THREADS=2)
# The verdict rules of the seed-001 findings table (scripts/seed001_findings.py) on a synthetic
# study made to agree with every finding and one made to contradict every one.
add_test(NAME "seed001 findings: the verdict rules on synthetic studies"
  COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/seed001_findings.py --self-test)
set_tests_properties("seed001 findings: the verdict rules on synthetic studies" PROPERTIES TIMEOUT 120)
add_test(NAME "layering: every include follows docs/architecture.md"
  COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/check_layering.py ${CMAKE_SOURCE_DIR})
add_test(NAME "layering: the checker finds includes against the table"
  COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/check_layering.py --self-test)
