# Bounded reliability scripts against the real server on loopback (tools/load/): load at
# twice the queue's capacity and a soak (a python3 stdlib client cycling through varied
# scenes), and the hostile-client catalogue through the production nginx configuration.
# Labels "load" and "hostile". 77 = skipped (curl, python3 or nginx missing); with
# SYLVA_REQUIRE_TOOLS=1 in the environment (CI) a missing tool fails the test instead.
# RUN_SERIAL: both measure latency, timeouts and resident memory, which other tests running
# beside them on the same cores would distort. On 2 cores: load and soak about 3.5 min, hostile 20 s.
add_test(NAME load_and_soak COMMAND ${CMAKE_SOURCE_DIR}/tools/load/load-test.sh $<TARGET_FILE:sylva>)
# TIMEOUT: 1.6 x its measured time (213 s alone on this 2-core machine with the 720-request
# soak), so a slowdown fails instead of hiding under a generous limit.
set_tests_properties(load_and_soak PROPERTIES LABELS load TIMEOUT 340 RUN_SERIAL TRUE
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
add_test(NAME hostile_clients_through_nginx COMMAND ${CMAKE_SOURCE_DIR}/tools/load/hostile-clients.sh $<TARGET_FILE:sylva>)
set_tests_properties(hostile_clients_through_nginx PROPERTIES LABELS hostile TIMEOUT 300 RUN_SERIAL TRUE
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
sylva_tool_test(load_and_soak hostile_clients_through_nginx)
