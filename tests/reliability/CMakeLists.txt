# Bounded reliability scripts against the real server on loopback (tools/load/): load at
# twice the queue's capacity and a soak (hey), and the hostile-client catalogue through
# the production nginx configuration. Labels "load" and "hostile"; 77 = skipped (tool missing).
add_test(NAME load_and_soak COMMAND ${CMAKE_SOURCE_DIR}/tools/load/load-test.sh $<TARGET_FILE:sylva>)
set_tests_properties(load_and_soak PROPERTIES LABELS load SKIP_RETURN_CODE 77 TIMEOUT 600
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
add_test(NAME hostile_clients_through_nginx COMMAND ${CMAKE_SOURCE_DIR}/tools/load/hostile-clients.sh $<TARGET_FILE:sylva>)
set_tests_properties(hostile_clients_through_nginx PROPERTIES LABELS hostile SKIP_RETURN_CODE 77 TIMEOUT 600
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
