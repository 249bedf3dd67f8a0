# Issue 11: calibrate -> combine -> apply -> export c-header -> a C program with
# include/imualign/runtime/correct.hpp on the same samples equals apply's output.
enable_language(C)
add_test(NAME cli.chain.c_header_equals_apply
  COMMAND /usr/bin/python3 ${IMUALIGN_SOURCE}/tests/cli/scripts/chain_c_header.py $<TARGET_FILE:imualign_cli>
          ${IMUALIGN_SOURCE} ${CLI_WORK}/chain_c_header ${CMAKE_C_COMPILER} ${CMAKE_CXX_COMPILER})
set_tests_properties(cli.chain.c_header_equals_apply PROPERTIES LABELS cli FAIL_REGULAR_EXPRESSION "FAIL ")
