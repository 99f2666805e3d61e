# Server tests: a real server on 127.0.0.1 and an ephemeral port, a real HTTP client.
# They render on lavapipe: label "server".
add_executable(sylva_server_tests server_support.cpp test_http.cpp test_http_errors.cpp test_http_schema.cpp test_http_process.cpp test_http_faults.cpp test_http_jobs.cpp)
pkg_check_modules(OIIO_SERVER_TEST REQUIRED IMPORTED_TARGET OpenImageIO)
target_link_libraries(sylva_server_tests PRIVATE sylva_http sylva_app GTest::gtest_main PkgConfig::OIIO_SERVER_TEST)
target_compile_definitions(sylva_server_tests PRIVATE SYLVA_TEST_ASSETS="${SYLVA_ASSETS_DIR}"
  SYLVA_BINARY="$<TARGET_FILE:sylva>")
add_dependencies(sylva_server_tests sylva)
sylva_target_defaults(sylva_server_tests)
# The ThreadSanitizer tree registers only the tests that exercise the server's threads
# (threaded-tests.txt); server_threaded_tests_exist fails when one of them is renamed away.
option(SYLVA_THREADED_SERVER_TESTS_ONLY "Register only the server tests of threaded-tests.txt (the tsan tree)" OFF)
if(SYLVA_THREADED_SERVER_TESTS_ONLY)
  file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/threaded-tests.txt threaded REGEX "^[A-Za-z]")
  list(JOIN threaded ":" threaded_filter)
  gtest_discover_tests(sylva_server_tests TEST_FILTER ${threaded_filter} PROPERTIES LABELS server DISCOVERY_TIMEOUT 60)
else()
  # Four processes of every test (each made its server once: sylva_gtest's SHARDS), but the
  # wall-time test alone, after the discovered test it is (serial_tests.cmake makes it run
  # alone, and says why).
  sylva_gtest(sylva_server_tests server SHARDS 4 ALONE HttpFaults.AdmissionByCostRefusesWhatWouldMissTheDeadline)
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/serial_tests.cmake)
endif()
add_test(NAME server_threaded_tests_exist
  COMMAND ${CMAKE_COMMAND} -DBINARY=$<TARGET_FILE:sylva_server_tests> -DLIST=${CMAKE_CURRENT_SOURCE_DIR}/threaded-tests.txt
          -P ${PROJECT_SOURCE_DIR}/tests/listed_tests_exist.cmake)
set_tests_properties(server_threaded_tests_exist PROPERTIES LABELS "fast;server")
