# Issue 12, items 2 and 3: the file system and non-finite numbers. Each case runs in its own
# folder (tests/cli/scripts/files_case.cmake): exact message, exit code, no output and no
# temporary left, every input byte-for-byte intact, /dev/null still a character device.
set(files_cat ${IMUALIGN_SOURCE}/tests/cli/catalogue)
set(files_six ${IMUALIGN_SOURCE}/examples/schedules/six_position_100dps.json)
function(files_case name)
  cmake_parse_arguments(C "" "EXIT;STDERR_HAS;SHELL"
    "ARGS;COPY;SYMLINK;HARDLINK;MKDIR;MKNOD;INPUTS;MUST_NOT_EXIST;MUST_EXIST;IS_SYMLINK;CHAR_DEVICE;DEPENDS" ${ARGN})
  if(NOT DEFINED C_EXIT)
    set(C_EXIT 0)
  endif()
  set(defs "")
  foreach(v ARGS COPY SYMLINK HARDLINK MKDIR MKNOD INPUTS MUST_NOT_EXIST MUST_EXIST IS_SYMLINK CHAR_DEVICE STDERR_HAS SHELL)
    string(REPLACE ";" "@@" val "${C_${v}}")
    list(APPEND defs "-D${v}=${val}")
  endforeach()
  add_test(NAME cli.files.${name}
    COMMAND ${CMAKE_COMMAND} "-DEXE=$<TARGET_FILE:imualign_cli>" -DWORK=${CLI_WORK}/files/${name}
      -DEXPECT_EXIT=${C_EXIT} ${defs}
      -P ${IMUALIGN_SOURCE}/tests/cli/scripts/files_case.cmake)
  set_tests_properties(cli.files.${name} PROPERTIES LABELS cli FIXTURES_REQUIRED "")
  if(C_DEPENDS)
    list(TRANSFORM C_DEPENDS PREPEND "cli.")
    set_tests_properties(cli.files.${name} PROPERTIES DEPENDS "${C_DEPENDS}")
  endif()
  set_property(GLOBAL APPEND PROPERTY imualign_files_tests cli.files.${name})
endfunction()

# --- An output that names an input of the same command: refused before anything is read,
# on every subcommand, whether it is the same name, a symlink, a hard link or ./d/../name.
# <tag> <command> <input flag> <input source> <input name> <output flag> [other args...]
function(same_as_input tag command in_flag src in_name out_flag)
  set(msg "the output ${out_flag} is the same file as the input ${in_flag} '${in_name}': refusing to overwrite an input (nothing was read or written)")
  set(common ${command} ${in_flag} ${in_name} ${ARGN})
  files_case(same_input_${tag}_plain EXIT 1 COPY "${src}=>${in_name}" INPUTS ${in_name}
    ARGS ${common} ${out_flag} ${in_name} STDERR_HAS "${msg}")
  files_case(same_input_${tag}_symlink EXIT 1 COPY "${src}=>${in_name}" SYMLINK "link_${in_name}=>${in_name}"
    INPUTS ${in_name} IS_SYMLINK link_${in_name}
    ARGS ${common} ${out_flag} link_${in_name} STDERR_HAS "${msg}")
  files_case(same_input_${tag}_hardlink EXIT 1 COPY "${src}=>${in_name}" HARDLINK "hard_${in_name}=>${in_name}"
    INPUTS ${in_name} hard_${in_name}
    ARGS ${common} ${out_flag} hard_${in_name} STDERR_HAS "${msg}")
  files_case(same_input_${tag}_dotdot EXIT 1 COPY "${src}=>${in_name}" MKDIR d INPUTS ${in_name}
    ARGS ${common} ${out_flag} ./d/../${in_name} STDERR_HAS "${msg}")
endfunction()
same_as_input(simulate_out simulate --schedule ${files_six} sched.json --out)
same_as_input(simulate_truth simulate --schedule ${files_six} sched.json --truth)
same_as_input(calibrate_log calibrate --log ${files_cat}/log_one_row.csv log.csv --out --schedule ${files_six})
same_as_input(calibrate_schedule calibrate --schedule ${files_six} sched.json --out --log ${files_cat}/log_one_row.csv)
same_as_input(calibrate_truth calibrate --truth ${files_cat}/cal_identity.json truth.json --out
  --log ${files_cat}/log_one_row.csv --schedule ${files_six})
same_as_input(calibrate_segments calibrate --segments-table ${files_cat}/seg_overlap.csv seg.csv --out
  --log ${files_cat}/imu_tiny.csv --method angle)
same_as_input(apply_in apply --in ${files_cat}/log_one_row.csv log.csv --out --calibration ${files_cat}/cal_identity.json)
same_as_input(apply_calibration apply --calibration ${files_cat}/cal_identity.json cal.json --out --in ${files_cat}/log_one_row.csv)
same_as_input(budget budget --input ${IMUALIGN_SOURCE}/examples/design/worked_case_1.toml case.toml --out)
same_as_input(plan_allan plan --allan-csv ${files_cat}/log_one_row.csv allan.csv --schedule-out)
same_as_input(plan_model plan --nominal-model ${files_cat}/cal_identity.json model.json --schedule-out)
same_as_input(field field-calibrate --log ${files_cat}/imu_tiny.csv log.csv --out)
same_as_input(segment segment --log ${files_cat}/imu_tiny.csv log.csv --out)
same_as_input(report report --calibration ${files_cat}/cal_identity.json cal.json --out)
same_as_input(export export --calibration ${files_cat}/cal_identity.json cal.json --out --format c-header)
same_as_input(allan_out allan --in ${files_cat}/log_one_row.csv log.csv --out)
same_as_input(allan_kalibr allan --in ${files_cat}/log_one_row.csv log.csv --kalibr)

# Standard output redirected onto an input (the commands without an output flag print).
files_case(stdout_is_input EXIT 1 COPY "${files_cat}/cal_identity.json=>cal.json" INPUTS cal.json
  SHELL "@EXE@ export --calibration cal.json --format c-header >> cal.json"
  STDERR_HAS "cal.json: standard output is the same file as the input --calibration: refusing to overwrite an input")

# --- An output that names another output.
files_case(same_output_simulate EXIT 1 COPY "${files_six}=>sched.json" INPUTS sched.json MUST_NOT_EXIST x.csv
  ARGS simulate --schedule sched.json --out x.csv --truth x.csv
  STDERR_HAS "x.csv: the output --truth is the same file as the output --out 'x.csv': give each output its own file")
files_case(same_output_simulate_dotdot EXIT 1 COPY "${files_six}=>sched.json" MKDIR d INPUTS sched.json MUST_NOT_EXIST x.csv
  ARGS simulate --schedule sched.json --out x.csv --truth ./d/../x.csv
  STDERR_HAS "./d/../x.csv: the output --truth is the same file as the output --out 'x.csv'")
files_case(same_output_allan EXIT 1 COPY "${files_cat}/log_one_row.csv=>log.csv" INPUTS log.csv MUST_NOT_EXIST k.yaml
  SYMLINK "link.yaml=>k.yaml" ARGS allan --in log.csv --out k.yaml --kalibr link.yaml
  STDERR_HAS "link.yaml: the output --kalibr is the same file as the output --out 'k.yaml'")

# --- Devices are written in place, never replaced (a device of our own where we can make one).
files_case(out_to_null_device COPY "${files_cat}/cal_identity.json=>cal.json" INPUTS cal.json
  MKNOD "null=>1,3" CHAR_DEVICE null ARGS export --calibration cal.json --format c-header --out null)
files_case(out_to_full_device EXIT 1 COPY "${files_cat}/cal_identity.json=>cal.json" INPUTS cal.json
  MKNOD "full=>1,7" CHAR_DEVICE full ARGS export --calibration cal.json --format c-header --out full
  STDERR_HAS "full: write failed: No space left on device")
files_case(out_to_fifo COPY "${files_cat}/cal_identity.json=>cal.json" INPUTS cal.json MUST_EXIST got.h
  SHELL "mkfifo pipe && (cat pipe > got.h &) && @EXE@ export --calibration cal.json --format c-header --out pipe && sleep 0.2 && test -p pipe && grep -q CALIBRATION_H got.h")

# --- A symlink output: the target is replaced (in its own folder), the link stays a link.
files_case(out_through_symlink COPY "${files_cat}/cal_identity.json=>cal.json;${files_cat}/cal_identity.json=>real/old.h"
  MKDIR real SYMLINK "link.h=>real/old.h" INPUTS cal.json IS_SYMLINK link.h MUST_EXIST real/old.h
  SHELL "@EXE@ export --calibration cal.json --format c-header --out link.h && grep -q CALIBRATION_H real/old.h")
files_case(out_through_dangling_symlink COPY "${files_cat}/cal_identity.json=>cal.json" MKDIR real
  SYMLINK "link.h=>real/new.h" INPUTS cal.json IS_SYMLINK link.h MUST_EXIST real/new.h
  ARGS export --calibration cal.json --format c-header --out link.h)

# --- Standard output that cannot be written: exit 1 and a message.
files_case(stdout_full_export EXIT 1 COPY "${files_cat}/cal_identity.json=>cal.json" INPUTS cal.json
  SHELL "@EXE@ export --calibration cal.json --format c-header > /dev/full"
  STDERR_HAS "standard output: write failed: No space left on device")
set(files_sim "@EXE@ simulate --schedule sched.json --seed 3 --out sim.csv --quiet 2> sim_err.txt")
files_case(stdout_full_calibrate_json EXIT 1 COPY "${files_six}=>sched.json" INPUTS sched.json
  SHELL "${files_sim} && @EXE@ calibrate --log sim.csv --schedule sched.json --json > /dev/full"
  STDERR_HAS "imualign calibrate: error: standard output: write failed: No space left on device")
files_case(stdout_full_summary EXIT 1 COPY "${files_six}=>sched.json" INPUTS sched.json
  SHELL "${files_sim} && @EXE@ calibrate --log sim.csv --schedule sched.json > /dev/full"
  STDERR_HAS "imualign calibrate: error: standard output: write failed: No space left on device")
files_case(stdout_broken_pipe EXIT 1 COPY "${files_six}=>sched.json" INPUTS sched.json
  SHELL "(@EXE@ simulate --schedule sched.json --out - --quiet 2> err.txt && echo 0 > rc || echo $? > rc) | head -c 10 > /dev/null && cat err.txt >&2 && exit $(cat rc)"
  STDERR_HAS "standard output: write failed: Broken pipe")

# --- The longest valid name (NAME_MAX = 255 bytes): the temporary name is shortened to fit.
string(REPEAT "n" 253 files_long)
files_case(name_max_output COPY "${files_cat}/cal_identity.json=>cal.json" INPUTS cal.json MUST_EXIST ${files_long}.h
  ARGS export --calibration cal.json --format c-header --out ${files_long}.h)

# --- Item 3: a sample whose squares overflow the Allan sums is refused where it is.
files_case(allan_1e160 EXIT 1 COPY "${files_cat}/files_allan_1e160.csv=>log.csv" INPUTS log.csv MUST_NOT_EXIST curve.csv
  ARGS allan --in log.csv --out curve.csv
  STDERR_HAS "log.csv:6:6: column 'gyro_x_dps': sample 1e160 is too large for the noise analysis: with 10 rows |x| must stay below 1e+137 (SI) or the Allan sums overflow; expected a sensor reading")

# --- After every command-line test (FIXTURES_CLEANUP of a fixture they all require; CTest
# runs it last, and also after any subset, e.g. `ctest -R cli.calibrate`): /dev/null is
# still a character device that can be written (issue 12: `--out /dev/null` used to replace
# it by a regular file).
add_test(NAME cli.zz_dev_null_still_a_device COMMAND sh -c "test -c /dev/null && echo probe > /dev/null")
set_tests_properties(cli.zz_dev_null_still_a_device PROPERTIES LABELS cli FIXTURES_CLEANUP imualign_dev_null)
function(files_require_dev_null_check)
  get_directory_property(all TESTS)
  foreach(t IN LISTS all)
    if(NOT t STREQUAL "cli.zz_dev_null_still_a_device")
      set_property(TEST ${t} APPEND PROPERTY FIXTURES_REQUIRED imualign_dev_null)
    endif()
  endforeach()
endfunction()
cmake_language(DEFER CALL files_require_dev_null_check)

# --- Item 3: 1.797e308 (the largest double) in an Allan input; item 6: the C header.
files_case(allan_1_797e308 EXIT 1 COPY "${files_cat}/files_allan_1_797e308.csv=>log.csv" INPUTS log.csv
  MUST_NOT_EXIST curve.csv ARGS allan --in log.csv --out curve.csv --kalibr k.yaml
  STDERR_HAS "log.csv:102:11: column 'gyro_y_dps': sample 1.797e308 is too large for the noise analysis")
files_case(export_bias_beyond_float EXIT 1 COPY "${files_cat}/files_cal_bias_beyond_float.json=>cal.json" INPUTS cal.json
  MUST_NOT_EXIST out.h ARGS export --calibration cal.json --format c-header --c-type float --out out.h
  STDERR_HAS "c-header: gyro bias = 1e+300 is outside the float range (|x| <= 3.40282347e+38); use --c-type double")
files_case(export_method_breaks_comment COPY "${files_cat}/files_cal_method_breaks_comment.json=>cal.json"
  "${files_cat}/files_use_header.c=>use.c" INPUTS cal.json MUST_EXIST out.h
  SHELL "@EXE@ export --calibration cal.json --format c-header --out out.h && cc -Wall -Wextra -Werror -pedantic -fsyntax-only -x c use.c && c++ -Wall -Wextra -Werror -pedantic -fsyntax-only -x c++ use.c && grep -q 'least-squares \\*\\\\x2f int evil' out.h")

# --- 1.797e308 where the other writers could overflow: refused, or every number written is
# finite (no inf, nan or null in the outputs).
files_case(plan_huge_noise EXIT 1 ARGS plan --arw-deg-rthr 1.797e308 --schedule-out s.json MUST_NOT_EXIST s.json
  STDERR_HAS "imualign plan: error: the Allan deviation never falls to the required")
files_case(budget_huge_width COPY "${IMUALIGN_SOURCE}/examples/design/worked_case_1.toml=>case.toml" INPUTS case.toml
  MUST_EXIST b.json
  SHELL "sed 's/^package_width_mm = .*/package_width_mm = 1.797e308/' case.toml > big.toml && @EXE@ budget --input big.toml --out b.json --json > stdout.json && ! grep -qiE '(^|[ ,:[])-?(inf|nan|null)([ ,]|\\]|$)' b.json stdout.json")
files_case(simulate_huge_bias COPY "${files_six}=>sched.json" INPUTS sched.json MUST_EXIST s.csv
  SHELL "@EXE@ simulate --schedule sched.json --bias-dps 1.797e308,0,0 --out s.csv --truth t.json --quiet 2> err.txt && ! grep -qiE '(^|[ ,:[])-?(inf|nan|null)([ ,]|\\]|$)' s.csv t.json")

# --- A link the kernel resolves but whose text names no file (/proc/self/fd/1 on a pipe):
# written in place.
files_case(out_proc_self_fd_pipe COPY "${files_cat}/cal_identity.json=>cal.json" INPUTS cal.json MUST_EXIST got.h
  SHELL "@EXE@ export --calibration cal.json --format c-header --out /proc/self/fd/1 | cat > got.h && grep -q CALIBRATION_H got.h")

# --- Non-finite numbers on the command line are refused before they reach a writer (inf is
# accepted only where it means "no limit": allowable --error-limit-*).
files_case(simulate_nan_bias EXIT 1 ARGS simulate --schedule ${files_six} --bias-dps nan,0,0 --out s.csv --quiet
  MUST_NOT_EXIST s.csv STDERR_HAS "imualign simulate: error: --bias-dps: expected three comma-separated numbers like 1,0,0; found 'nan,0,0' (expected a finite number, found 'nan')")
files_case(simulate_inf_vibration EXIT 1 ARGS simulate --schedule ${files_six} --vibration-dps 0,inf,0 --out s.csv --quiet
  MUST_NOT_EXIST s.csv STDERR_HAS "--vibration-dps: expected three comma-separated numbers like 1,0,0; found '0,inf,0' (expected a finite number, found 'inf')")
files_case(impact_inf_matrix EXIT 1 ARGS impact --rate-dps 0,0,30 --sensitivity-matrix 1,0,0,0,1,0,0,0,inf --json
  STDERR_HAS "--sensitivity-matrix: expected 9 comma-separated numbers; found '1,0,0,0,1,0,0,0,inf' (expected a finite number, found 'inf')")
files_case(accel_nan_gravity EXIT 2 ARGS calibrate-accel --log ${files_cat}/imu_tiny.csv --gravity-m-s2 nan
  STDERR_HAS "--gravity-m-s2: expected a finite number, found 'nan'")
files_case(allan_overflowing_flag EXIT 2 COPY "${files_cat}/log_one_row.csv=>log.csv" INPUTS log.csv MUST_NOT_EXIST c.csv
  ARGS allan --in log.csv --fit-max-tau-s 1e999 --out c.csv
  STDERR_HAS "--fit-max-tau-s: expected a finite number, found '1e999' (beyond the range of a double, about 1.8e308)")
