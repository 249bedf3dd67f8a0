# Issue 11 and issue 12 items 3 and 5: `apply` with gyro-only, accelerometer-only and
# two-sensor calibration files on logs with and without accelerometer columns (each either
# corrects or refuses), the plausibility refusals, overflow in the correction, and
# `combine`. Inputs in tests/cli/catalogue/spine_*.
set(sp ${IMUALIGN_SOURCE}/tests/cli/catalogue)

# name, calibration, log, exit, stderr text (refusals: literal, after the file named first), extra args
function(spine_apply name cal log exit_code message)
  if(exit_code EQUAL 0)
    imualign_cli_test(NAME catalogue.spine_${name} ARGS apply -q --calibration ${sp}/${cal} --in ${sp}/${log}
      --out spine_${name}.csv ${ARGN} MUST_EXIST spine_${name}.csv)
  else()
    imualign_cli_test(NAME catalogue.spine_${name} EXIT ${exit_code} ARGS apply -q --calibration ${sp}/${cal}
      --in ${sp}/${log} --out spine_${name}.csv ${ARGN} STDERR_HAS "${message}" MUST_NOT_EXIST spine_${name}.csv)
  endif()
endfunction()

set(no_accel_block "header: the log has accelerometer columns but the calibration has no accelerometer block; give --gyro-only to copy them uncorrected")
set(no_gyro_block "header: the log has gyro columns but the calibration has no gyro block; give --accel-only to copy them uncorrected")
set(no_accel_cols "header: the calibration corrects the accelerometer but the log has no accelerometer columns")

# gyro-only file
spine_apply(gyro_file_gyro_log spine_cal_gyro.json spine_log_gyro.csv 0 "")
spine_apply(gyro_file_imu_log spine_cal_gyro.json spine_log_imu.csv 1 "spine_log_imu.csv:1: ${no_accel_block}")
spine_apply(gyro_file_imu_log_gyro_only spine_cal_gyro.json spine_log_imu.csv 0 "" --gyro-only)
# accelerometer-only file
spine_apply(accel_file_gyro_log spine_cal_accel.json spine_log_gyro.csv 1 "spine_log_gyro.csv:1: ${no_accel_cols}")
spine_apply(accel_file_imu_log spine_cal_accel.json spine_log_imu.csv 1 "spine_log_imu.csv:1: ${no_gyro_block}")
spine_apply(accel_file_imu_log_accel_only spine_cal_accel.json spine_log_imu.csv 0 "" --accel-only)
# two-sensor file (with g-sensitivity)
spine_apply(imu_file_imu_log spine_cal_imu.json spine_log_imu.csv 0 "")
spine_apply(imu_file_gyro_log spine_cal_imu.json spine_log_gyro.csv 1 "spine_log_gyro.csv:1: ${no_accel_cols}")
spine_apply(imu_file_gyro_only_drops_g_sensitivity spine_cal_imu.json spine_log_imu.csv 1
  "spine_cal_imu.json: gyro_g_sensitivity: the gyro correction needs the corrected accelerometer" --gyro-only)
# issue 12 item 5: plausibility
spine_apply(suspect spine_cal_suspect.json spine_log_gyro.csv 1
  "spine_cal_suspect.json: suspect: the calibration is marked SUSPECT")
spine_apply(suspect_allowed spine_cal_suspect.json spine_log_gyro.csv 0 "" --allow-suspect)
spine_apply(ill_conditioned spine_cal_illcond.json spine_log_gyro.csv 1
  "spine_cal_illcond.json: gyro: M has condition number 1999998.999851 (above 1e3)")
spine_apply(ill_conditioned_forced spine_cal_illcond.json spine_log_gyro.csv 0 "" --force)
spine_apply(mirrored spine_cal_mirror.json spine_log_gyro.csv 1
  "spine_cal_mirror.json: gyro: det(M) = -1.000000 is negative: the correction mirrors the axes")
spine_apply(mirrored_forced spine_cal_mirror.json spine_log_gyro.csv 0 "" --force)
# issue 12 item 3: a finite sample that overflows in the correction
spine_apply(gyro_overflow spine_cal_half.json spine_log_gyro_overflow.csv 1
  "spine_log_gyro_overflow.csv:3:6: column 'gyro_x_dps': the correction of this row overflows" --gyro-only)
spine_apply(accel_overflow spine_cal_half.json spine_log_accel_overflow.csv 1
  "spine_log_accel_overflow.csv:3:10: column 'accel_y_m_s2': the correction of this row overflows")
# the reserved temperature key
spine_apply(temperature_reserved spine_cal_temperature.json spine_log_gyro.csv 1
  "spine_cal_temperature.json:1:160: temperature: is reserved for temperature terms")

# combine
imualign_cli_test(NAME catalogue.spine_combine ARGS combine --gyro ${sp}/spine_cal_gyro.json --accel ${sp}/spine_cal_accel.json
  --out spine_combined.json MUST_EXIST spine_combined.json)
imualign_cli_test(NAME catalogue.spine_combine_applies DEPENDS catalogue.spine_combine ARGS apply -q
  --calibration spine_combined.json --in ${sp}/spine_log_imu.csv --out spine_combined.csv MUST_EXIST spine_combined.csv)
imualign_cli_test(NAME catalogue.spine_combine_frames EXIT 1 ARGS combine --gyro ${sp}/spine_cal_gyro.json
  --accel ${sp}/spine_cal_accel_fixture.json --out spine_combine_frames.json
  STDERR_HAS "spine_cal_accel_fixture.json: frame: \"fixture\" differs from the frame \"global\""
  MUST_NOT_EXIST spine_combine_frames.json)
imualign_cli_test(NAME catalogue.spine_combine_overlap EXIT 1 ARGS combine --gyro ${sp}/spine_cal_imu.json
  --accel ${sp}/spine_cal_accel.json --out spine_combine_overlap.json
  STDERR_HAS "spine_cal_imu.json: accelerometer: this file already holds an accelerometer block"
  MUST_NOT_EXIST spine_combine_overlap.json)
imualign_cli_test(NAME catalogue.spine_combine_no_gyro EXIT 1 ARGS combine --gyro ${sp}/spine_cal_accel.json
  --accel ${sp}/spine_cal_accel.json --out spine_combine_no_gyro.json
  STDERR_HAS "spine_cal_accel.json: gyro: missing: --gyro needs a file with a gyro block"
  MUST_NOT_EXIST spine_combine_no_gyro.json)

# calibrate-accel --out: the Ferraris file holds accelerometer, gyro and g-sensitivity
# (real imucal session, when ../shared/data is present).
if(EXISTS ${IMUALIGN_SHARED_DATA}/imucal/annotated_session.csv)
  imualign_cli_test(NAME catalogue.spine_ferraris_out ARGS calibrate-accel --imucal ${IMUALIGN_SHARED_DATA}/imucal/annotated_session.csv
    --sample-rate-hz 204.8 --gravity-m-s2 9.81 --out spine_ferraris.json STDERR "calibrate-accel: wrote spine_ferraris.json"
    MUST_EXIST spine_ferraris.json)
  imualign_cli_test(NAME catalogue.spine_ferraris_has_both DEPENDS catalogue.spine_ferraris_out EXIT 1
    ARGS combine --gyro spine_ferraris.json --accel ${sp}/spine_cal_accel.json --out spine_ferraris_combined.json
    STDERR_HAS "spine_ferraris.json: accelerometer: this file already holds an accelerometer block"
    MUST_NOT_EXIST spine_ferraris_combined.json)
endif()
# calibrate-accel --frame: a fixture's frame can be named (six-position, Ferraris); least
# squares keeps its own triad's frame, so naming it after the platform is refused.
imualign_cli_test(NAME catalogue.spine_accel_frame_least_squares ARGS calibrate-accel --log ${sp}/imu_tiny.csv
  --frame global --out spine_accel_frame.json EXIT 1 MUST_NOT_EXIST spine_accel_frame.json
  STDERR_HAS "--frame: least squares expresses the accelerometer in its own triad's frame (x axis, x-y plane), named 'accelerometer_triad'; a fixture frame such as 'global' needs the six-position method (poses labelled x_p..z_a) or --imucal")
