# The time axis of a rate-table log (issue 12, item 1) and glitch samples (item 3). The
# logs are made in cli_work from one simulated six-position session at 200 Hz
# (tests/cli/scripts/timeaxis_edit.cmake): 1.2 s late (head dropped), 1.5 s early (rest
# prepended), a ramp inside the window of step 3; and a session on a table that never turned.
set(ta_six ${IMUALIGN_SOURCE}/examples/schedules/six_position_100dps.json)
imualign_cli_test(NAME timeaxis.simulate
  ARGS simulate --schedule ${ta_six} --sample-rate-hz 200 --seed 5 --quiet --out timeaxis_sim.csv --truth timeaxis_truth.json
  MUST_EXIST timeaxis_truth.json)
imualign_cli_test(NAME timeaxis.simulate_static
  ARGS simulate --schedule ${IMUALIGN_SOURCE}/tests/cli/catalogue/timeaxis_static_schedule.json --sample-rate-hz 200 --seed 6
       --quiet --out timeaxis_static.csv
  MUST_EXIST timeaxis_static.csv)
function(timeaxis_make name mode)
  add_test(NAME cli.timeaxis.make_${name}
    COMMAND ${CMAKE_COMMAND} -DWORKDIR=${CLI_WORK} -DIN=timeaxis_sim.csv -DOUT=timeaxis_${name}.csv -DMODE=${mode} ${ARGN}
            -P ${IMUALIGN_SOURCE}/tests/cli/scripts/timeaxis_edit.cmake)
  set_tests_properties(cli.timeaxis.make_${name} PROPERTIES LABELS cli DEPENDS cli.timeaxis.simulate)
endfunction()
timeaxis_make(late drop -DROWS=240)
timeaxis_make(early prepend -DROWS=300)
timeaxis_make(ramp ramp -DROWS=200 -DFROM=6600)
timeaxis_make(spikes spikes -DROWS=1600 -DFROM=9000 -DEVERY=20)
timeaxis_make(glitch spikes -DROWS=1 -DFROM=4000 -DEVERY=1)

# bad_input for logs made in cli_work: exact message after the log's name, exit code, no output.
function(timeaxis_bad_input name exit_code log dep message)
  if(NOT ARGN MATCHES "--schedule;")
    set(schedule --schedule ${ta_six})
  endif()
  imualign_cli_test(NAME catalogue.timeaxis_${name} EXIT ${exit_code} DEPENDS ${dep}
    ARGS calibrate --log ${log} ${schedule} --out catalogue_timeaxis_${name}.out ${ARGN}
    STDERR_HAS "${log}${message}" MUST_NOT_EXIST catalogue_timeaxis_${name}.out)
endfunction()
timeaxis_bad_input(log_late 1 timeaxis_late.csv timeaxis.make_late
  ": the log does not start where --schedule-offset 0 puts the schedule: the ramps put schedule t = 0 at log t_s = 0.000 s, 1.200 s earlier. Use --schedule-offset auto, or --time-offset-s 0.000 --schedule-offset 0 (offset found -1.2"
  --schedule-offset 0)
timeaxis_bad_input(log_early 1 timeaxis_early.csv timeaxis.make_early
  ": the log does not start where --schedule-offset 0 puts the schedule: the ramps put schedule t = 0 at log t_s = 0.000 s, 1.500 s later. Use --schedule-offset auto, or --time-offset-s 0.000 --schedule-offset 0 (offset found +1.5"
  --schedule-offset 0)
timeaxis_bad_input(log_late_given_offset 1 timeaxis_late.csv timeaxis.make_late
  ": the log does not start where --schedule-offset -1 puts the schedule: the ramps put schedule t = 0 at log t_s = 0.000 s, 0.200 s earlier."
  --schedule-offset -1)
timeaxis_bad_input(not_determinable 1 timeaxis_static.csv timeaxis.simulate_static
  ": cannot determine the time offset between the schedule and the log: the log does not show the schedule's motion (the commanded rates fit the measured ones with a gain of ")
timeaxis_bad_input(ramp_inside 1 timeaxis_ramp.csv timeaxis.make_ramp
  ":6203: the rate inside the window of step 3 ('+y 100 dps', t_s = [31, 41] s) is not constant: its ")
timeaxis_bad_input(spiky_window 1 timeaxis_spikes.csv timeaxis.make_spikes
  ":9003: 80 of the 2001 samples inside step 4 ('-y 100 dps') lie beyond 6 sigma of the noise from their neighbours (more than 1 %): the window is disturbed (spikes, a bad connection, interference), not a few glitches. Re-record it")
timeaxis_bad_input(ramps_off_schedule 1 timeaxis_sim.csv timeaxis.simulate
  ": the ramps are not where the schedule says: the ramp "
  --schedule ${IMUALIGN_SOURCE}/tests/cli/catalogue/timeaxis_rate_104_schedule.json)
imualign_cli_test(NAME timeaxis.bad_offset_flag DEPENDS timeaxis.simulate
  ARGS calibrate --log timeaxis_sim.csv --schedule ${ta_six} --schedule-offset soon --out catalogue_timeaxis_flag.out
  EXIT 1 STDERR_HAS "--schedule-offset: expected auto or a number of seconds, found 'soon'"
  MUST_NOT_EXIST catalogue_timeaxis_flag.out)

# The issue's reproducer: 1.2 s late (and 1.5 s early) with the default --schedule-offset
# auto: the offset is found, printed with its sigma, applied and written to the file.
imualign_cli_test(NAME timeaxis.late_auto DEPENDS timeaxis.make_late
  ARGS calibrate --log timeaxis_late.csv --schedule ${ta_six} --truth timeaxis_truth.json --out timeaxis_late_cal.json
  STDOUT "schedule offset -1\\.2000[0-9]* s \\+/- [0-9.e-]+ s \\(1 sigma\\), applied -1\\.2000"
  MUST_EXIST timeaxis_late_cal.json)
imualign_cli_test(NAME timeaxis.late_auto_json DEPENDS timeaxis.make_late
  ARGS calibrate --log timeaxis_late.csv --schedule ${ta_six} --json
  STDOUT "\"schedule_offset_mode\": \"auto\",[^}]*\"schedule_offset_s\": -1\\.2000[0-9]*,[^}]*\"sigma_schedule_offset_s\": [0-9.e-]+,[^}]*\"schedule_offset_applied_s\": -1\\.2000")
imualign_cli_test(NAME timeaxis.early_auto DEPENDS timeaxis.make_early
  ARGS calibrate --log timeaxis_early.csv --schedule ${ta_six}
  STDOUT "schedule offset \\+1\\.(5000|4999)[0-9]* s \\+/- [0-9.e-]+ s \\(1 sigma\\), applied \\+1\\.(5000|4999)")
imualign_cli_test(NAME timeaxis.on_time DEPENDS timeaxis.simulate
  ARGS calibrate --log timeaxis_sim.csv --schedule ${ta_six} --schedule-offset 0
  STDOUT "agrees with --schedule-offset 0.*outliers rejected: 0 in all")
# One glitch sample of +3 deg/s (about 40 sigma at 200 Hz) inside the window of step 2: left out and counted.
imualign_cli_test(NAME timeaxis.glitch DEPENDS timeaxis.make_glitch
  ARGS calibrate --log timeaxis_glitch.csv --schedule ${ta_six} --out timeaxis_glitch_cal.json
  STDOUT "outliers rejected: 1 in all \\(beyond 6 sigma\\), step 2: 1"
  MUST_EXIST timeaxis_glitch_cal.json)
