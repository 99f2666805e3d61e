# libFuzzer targets (clang; built in the `sanitize` tree, SYLVA_FUZZ): the scene request parser
# and validator with the error body a refusal is answered with, the batch job parser, and
# Sylva's own species and element-metadata parsers. Each replays its regressions
# (regressions/<target>-*, once each) and then fuzzes SYLVA_FUZZ_SECONDS from its seed corpus
# (corpus/<target>/, which holds the regressions too), label "fuzz"; findings are written to
# build/sanitize/tests/fuzz/findings/ and fail the test.
foreach(target scene job species element)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE sylva::scene sylva::model)
  target_compile_definitions(fuzz_${target} PRIVATE SYLVA_FUZZ_ASSETS="${SYLVA_ASSETS_DIR}")
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  set(work ${CMAKE_CURRENT_BINARY_DIR}/work/${target})
  add_test(NAME fuzz_${target}
    COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
      sh -c "mkdir -p '${work}' '${CMAKE_CURRENT_BINARY_DIR}/findings' && cp -r '${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target}/.' '${work}/' && exec \"$0\" -max_total_time=${SYLVA_FUZZ_SECONDS} -max_len=8192 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix='${CMAKE_CURRENT_BINARY_DIR}/findings/${target}-' '${work}'"
      $<TARGET_FILE:fuzz_${target}>)
  set_tests_properties(fuzz_${target} PROPERTIES LABELS fuzz TIMEOUT 300)
  # Every input that once failed (regressions/<target>-*), run once as it is: libFuzzer runs
  # each file it is given and exits non-zero on a crash, a sanitizer report or a timeout.
  file(GLOB regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target}-*)
  if(regressions)
    add_test(NAME fuzz_${target}_regressions
      COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
        $<TARGET_FILE:fuzz_${target}> -timeout=10 -rss_limit_mb=2048 ${regressions})
    set_tests_properties(fuzz_${target}_regressions PROPERTIES LABELS fuzz TIMEOUT 120)
  endif()
endforeach()
target_link_libraries(fuzz_scene PRIVATE sylva::api)
target_link_libraries(fuzz_job PRIVATE sylva::api sylva::batch)
