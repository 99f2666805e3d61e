# Included by ctest after the discovered server tests (TEST_INCLUDE_FILES): the tests that
# measure wall time against a prediction run alone, not beside another test on the same cores.
# HttpFaults.AdmissionByCost...: admitted frames must finish before their deadline, which
# the estimate computes for a device that is not shared with another test.
set_tests_properties(HttpFaults.AdmissionByCostRefusesWhatWouldMissTheDeadline PROPERTIES RUN_SERIAL TRUE)
