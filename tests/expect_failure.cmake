# Runs a command that must fail cleanly: it must exit with status EXPECT_RC (a normal exit,
# not a signal or an abort) and its output (stdout and stderr together) must match the
# regular expression EXPECT_OUTPUT. Anything else fails, with what the command did.
#
#   cmake -DEXPECT_RC=1 -DEXPECT_OUTPUT=<regex> [-DTIMEOUT=<seconds>] -P expect_failure.cmake -- <command> [<arg>...]
#   cmake -DCOMMAND=<command;arg;...> -DEXPECT_RC=1 -DEXPECT_OUTPUT=<regex> -P expect_failure.cmake
#
# The words after `--` are the command and its arguments, each as given; COMMAND is the
# same as a CMake list.
# The command inherits the environment, so a test's ENVIRONMENT property reaches it.
cmake_minimum_required(VERSION 3.20)

set(command "")
set(after_separator FALSE)
math(EXPR last "${CMAKE_ARGC} - 1")
foreach(i RANGE ${last})
  if(after_separator)
    string(REPLACE ";" "\\;" word "${CMAKE_ARGV${i}}")  # one argument, semicolons and all
    list(APPEND command "${word}")
  elseif(CMAKE_ARGV${i} STREQUAL "--")
    set(after_separator TRUE)
  endif()
endforeach()
if(command STREQUAL "" AND DEFINED COMMAND)
  set(command ${COMMAND})
endif()
if(command STREQUAL "")
  message(FATAL_ERROR "expect_failure.cmake: no command (give it after `--`, or as -DCOMMAND=...)")
endif()
if(NOT DEFINED EXPECT_RC OR NOT EXPECT_RC MATCHES "^[0-9]+$")
  message(FATAL_ERROR "expect_failure.cmake: EXPECT_RC must be an exit status (0 to 255), got '${EXPECT_RC}'")
endif()
if(NOT DEFINED EXPECT_OUTPUT OR EXPECT_OUTPUT STREQUAL "")
  message(FATAL_ERROR "expect_failure.cmake: EXPECT_OUTPUT (a regular expression the output must match) is required")
endif()
set(timeout_args "")
if(DEFINED TIMEOUT)
  set(timeout_args TIMEOUT ${TIMEOUT})
endif()

list(JOIN command " " shown)
execute_process(COMMAND ${command} RESULT_VARIABLE rc OUTPUT_VARIABLE output ERROR_VARIABLE output ${timeout_args})
message("$ ${shown}\n${output}(exit: ${rc})")

# A number is the exit status of a normal exit; a signal, an abort or a timeout is text
# ("Segmentation fault", "Child aborted", "Process terminated due to timeout").
if(NOT rc MATCHES "^[0-9]+$")
  message(FATAL_ERROR "expected exit status ${EXPECT_RC}, but the command did not exit normally: ${rc}")
endif()
if(NOT rc EQUAL EXPECT_RC)
  message(FATAL_ERROR "expected exit status ${EXPECT_RC}, got ${rc}")
endif()
if(NOT output MATCHES "${EXPECT_OUTPUT}")
  message(FATAL_ERROR "exit status ${rc} as expected, but the output does not match: ${EXPECT_OUTPUT}")
endif()
