# The examples keep working: the C++ example and the shell ladder. They run through
# run_cli_test.cmake like every CLI test, so the exit code is checked too (a later step such
# as apply or the recalibration failing fails the test; PASS_REGULAR_EXPRESSION alone
# would ignore it).
foreach(v ARGS STDERR STDERR_HAS STDIN MUST_EXIST MUST_NOT_EXIST DEPENDS REQUIRES)
  unset(T_${v})
endforeach()
set(T_EXIT 0)
set(T_STDOUT "rotation about z: 0\\.49[0-9]+ deg .*corrected \\(0\\.00[0-9]+, (29\\.99|30\\.00)[0-9]+")
imualign_checked_test(example.cpp_api "$<TARGET_FILE:example_calibrate_in_code>")
set(T_ARGS ${IMUALIGN_SOURCE}/examples/01_rate_table_default/run.sh)
set(T_STDOUT "largest axis-to-frame error: [0-9.]+e-0[3-9] deg.*Files in [^\n]*session_corrected\\.csv")
imualign_checked_test(example.01_rate_table_default bash)
# Example 02 ends by calibrating the corrected log again: M must come out as the identity.
set(T_ARGS ${IMUALIGN_SOURCE}/examples/02_auto_segments_earth_rate/run.sh)
# The three rows of M: 1 on the diagonal and 0 off it to 1e-4 (the sigmas are ~1e-5).
set(T_STDOUT "largest axis-to-frame error: [0-9.]+e-0[3-9] deg.*identity within its 1 sigma[^\n]*\nM, sensitivity[^\n]*\n +(1\\.0000|0\\.9999)[0-9]* \\+/- [0-9.e-]+ +-?0\\.0000[0-9]* \\+/- [0-9.e-]+ +-?0\\.0000[0-9]* \\+/-[^\n]*\n +-?0\\.0000[0-9]* \\+/- [0-9.e-]+ +(1\\.0000|0\\.9999)[0-9]* \\+/- [0-9.e-]+ +-?0\\.0000[0-9]* \\+/-[^\n]*\n +-?0\\.0000[0-9]* \\+/- [0-9.e-]+ +-?0\\.0000[0-9]* \\+/- [0-9.e-]+ +(1\\.0000|0\\.9999)[0-9]* \\+/-[^\n]*\n")
imualign_checked_test(example.02_auto_segments_earth_rate bash)
foreach(ex 01_rate_table_default 02_auto_segments_earth_rate)
  set_tests_properties(example.${ex} PROPERTIES
    ENVIRONMENT "IMUALIGN_BIN=$<TARGET_FILE:imualign_cli>;IMUALIGN_OUT=${CLI_WORK}/${ex}")
endforeach()
unset(T_ARGS)
unset(T_STDOUT)
unset(T_EXIT)
