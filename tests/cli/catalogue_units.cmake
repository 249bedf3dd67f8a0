# A log in the wrong unit (issue 12 item 5): every gyro calibration refuses a scale factor
# outside [0.5, 2] and names the likely slip (core/scale_check.hpp), unless
# --allow-unusual-scale. The logs are made in cli_work by tests/cli/scripts/units_rescale.py
# (columns rescaled, header renamed) and units_turns.py (a turn session for the angle method).
set(units_py /usr/bin/python3)
set(units_six ${IMUALIGN_SOURCE}/examples/schedules/six_position_100dps.json)
function(units_make name dep)
  add_test(NAME cli.units.make_${name} COMMAND ${units_py} ${ARGN})
  set_tests_properties(cli.units.make_${name} PROPERTIES LABELS cli WORKING_DIRECTORY ${CLI_WORK})
  if(dep)
    set_tests_properties(cli.units.make_${name} PROPERTIES DEPENDS cli.${dep} FIXTURES_REQUIRED cli.${dep})
    set_property(GLOBAL APPEND PROPERTY IMUALIGN_CLI_FIXTURES cli.${dep})
  endif()
endfunction()
set(units_rescale ${IMUALIGN_SOURCE}/tests/cli/scripts/units_rescale.py)
# calibrate --schedule on the default simulated session (deg/s columns, cli.simulate.default).
units_make(dps_as_rad_s simulate.default ${units_rescale} sim_default.csv units_dps_as_rad_s.csv 1 1 3 _dps _rad_s)
units_make(rad_s_as_dps simulate.default ${units_rescale} sim_default.csv units_rad_s_as_dps.csv 0.017453292519943295 1 3)
units_make(mdps_as_dps simulate.default ${units_rescale} sim_default.csv units_mdps_as_dps.csv 1000 1 3)
units_make(counts simulate.default ${units_rescale} sim_default.csv units_counts.csv 131.07 1 3)

function(units_bad name log dep message)
  imualign_cli_test(NAME catalogue.units_${name} EXIT 1 DEPENDS ${dep}
    ARGS ${ARGN} --out catalogue_units_${name}.out
    STDERR_HAS "${message}" MUST_NOT_EXIST catalogue_units_${name}.out)
endfunction()
units_bad(dps_as_rad_s units_dps_as_rad_s.csv units.make_dps_as_rad_s
  "The log reads 57.49 times the schedule's rate: the log looks like deg/s labelled rad/s (ratio 180/pi = 57.3). Otherwise check the schedule's order and axes"
  calibrate --log units_dps_as_rad_s.csv --schedule ${units_six})
units_bad(rad_s_as_dps units_rad_s_as_dps.csv units.make_rad_s_as_dps
  "units_rad_s_as_dps.csv: cannot determine the time offset between the schedule and the log: the log does not show the schedule's motion (the commanded rates fit the measured ones with a gain of 0.01746 at best, a gyro gives about 1; the log looks like rad/s labelled deg/s (ratio pi/180 = 0.01745))"
  calibrate --log units_rad_s_as_dps.csv --schedule ${units_six})
units_bad(mdps_as_dps units_mdps_as_dps.csv units.make_mdps_as_dps
  "The log reads 1003 times the schedule's rate: the log looks like mdps (or mrad/s) labelled deg/s (or rad/s) (ratio 1000)"
  calibrate --log units_mdps_as_dps.csv --schedule ${units_six})
units_bad(counts units_counts.csv units.make_counts
  "The log reads 131.5 times the schedule's rate: raw counts or a wrong scale in the log (no unit slip gives this ratio)"
  calibrate --log units_counts.csv --schedule ${units_six})

# calibrate --method angle on a turn session whose deg/s numbers are labelled rad/s; the
# same session labelled right calibrates (so the refusal is the unit's).
units_make(turns_dps "" ${IMUALIGN_SOURCE}/tests/cli/scripts/units_turns.py units_turns_dps.csv units_turns_seg.csv dps)
units_make(turns_rad_s "" ${IMUALIGN_SOURCE}/tests/cli/scripts/units_turns.py units_turns_rad_s.csv units_turns_seg_rad_s.csv rad_s)
imualign_cli_test(NAME units.angle_right_unit DEPENDS units.make_turns_dps
  ARGS calibrate --method angle --log units_turns_dps.csv --segments-table units_turns_seg.csv --out units_turns_ok.json
  STDOUT "scale" MUST_EXIST units_turns_ok.json)
units_bad(angle_dps_as_rad_s units_turns_rad_s.csv units.make_turns_rad_s
  "units_turns_seg_rad_s.csv: angle-method calibration: gyro scale factors 57.3, 57.3, 57.29 are outside [0.5, 2]: the log looks like deg/s labelled rad/s (ratio 180/pi = 57.3); fix the log's unit, or give --allow-unusual-scale for a raw-count calibration"
  calibrate --method angle --log units_turns_rad_s.csv --segments-table units_turns_seg_rad_s.csv)

# field-calibrate on the T265 session (../shared/data) with its rad/s gyro numbers rescaled.
set(units_t265 ${IMUALIGN_SHARED_DATA}/imu_tk_t265)
if(EXISTS ${units_t265}/t265_gyr.mat AND EXISTS ${units_t265}/t265_acc.mat)
  units_make(t265_deg "" ${units_rescale} ${units_t265}/t265_gyr.mat units_t265_gyr_deg.mat 57.29577951308232 1 3)
  units_make(t265_rad "" ${units_rescale} ${units_t265}/t265_gyr.mat units_t265_gyr_rad.mat 0.017453292519943295 1 3)
  units_make(t265_x2_5 "" ${units_rescale} ${units_t265}/t265_gyr.mat units_t265_gyr_x2_5.mat 2.5 1 3)
  # The ratios are over the moves between the static intervals; the gyro test of static
# detection (issue 13, E67) drops accelerometer-quiet windows that turn (45 -> 43 intervals
# on this log), so they moved from 63.42 and 2.767.
set(units_field field-calibrate --imu-tk-acc ${units_t265}/t265_acc.mat --rebuild-time --gravity-m-s2 9.8016)
  units_bad(field_rad_s_as_deg units_t265_gyr_deg.mat units.make_t265_deg
    "gyro field calibration: on every move that tilts more than 20 deg the gyro turns at least 64.52 times the tilt that gravity shows (a gyro in its unit turns about 1 time it on a direct move, never less): the log looks like deg/s labelled rad/s (ratio 180/pi = 57.3); fix the log's unit, or give --allow-unusual-scale for a raw-count calibration"
    ${units_field} --imu-tk-gyro units_t265_gyr_deg.mat)
  units_bad(field_deg_as_rad_s units_t265_gyr_rad.mat units.make_t265_rad
    "the gyro turns at least 0.01934 times the tilt that gravity shows (a gyro in its unit turns about 1 time it on a direct move, never less): the log looks like rad/s labelled deg/s (ratio pi/180 = 0.01745)"
    ${units_field} --imu-tk-gyro units_t265_gyr_rad.mat)
  units_bad(field_wrong_scale units_t265_gyr_x2_5.mat units.make_t265_x2_5
    "the gyro turns at least 2.815 times the tilt that gravity shows (a gyro in its unit turns about 1 time it on a direct move, never less): raw counts or a wrong scale in the log (no unit slip gives this ratio)"
    ${units_field} --imu-tk-gyro units_t265_gyr_x2_5.mat)
  # Accepted with the flag (the residual check then judges it: SUSPECT, exit 3).
  imualign_cli_test(NAME units.field_allowed DEPENDS units.make_t265_x2_5 EXIT 3
    ARGS ${units_field} --imu-tk-gyro units_t265_gyr_x2_5.mat --allow-unusual-scale --out units_field_allowed.json
    MUST_EXIST units_field_allowed.json)
else()
  imualign_cli_test(NAME units.field_rad_s_as_deg REQUIRES ${units_t265}/t265_gyr.mat ARGS --version)
endif()

# simulate: sample rates outside [1, 1e6] Hz (1e308 gave a header-only log) and counts that
# are no sane integer are refused before anything is written.
foreach(rate 1e308 1e7 0.5 1e-300)
  imualign_cli_test(NAME catalogue.units_simulate_rate_${rate} EXIT 1
    ARGS simulate --schedule ${units_six} --quiet --sample-rate-hz ${rate} --out catalogue_units_rate_${rate}.csv
    STDERR_HAS "is outside [1, 1e+06] Hz (a MEMS gyro log is sampled at 1 Hz to 1 MHz)"
    MUST_NOT_EXIST catalogue_units_rate_${rate}.csv)
endforeach()
