# Bad-input catalogue, issue 12 items 4 and 5 (helper "readers"): an input file means one
# thing. Rows use bad_input() from catalogue.cmake (exact message after the file name,
# exit code, no output left); inputs are tests/cli/catalogue/readers_*.
set(six ${IMUALIGN_SOURCE}/examples/schedules/six_position_100dps.json)

# A readers row for commands bad_input() does not wire: <command> <flag> <file> "<message>" [args].
function(readers_bad name exit_code command flag file message)
  imualign_cli_test(NAME catalogue.${name} EXIT ${exit_code}
    ARGS ${command} ${flag} ${cat_dir}/${file} ${ARGN}
    STDERR_HAS "${file}${message}" MUST_NOT_EXIST catalogue_${name}.out)
endfunction()

# --- Duplicate keys: every JSON reader goes through io::parse_json, which refuses them.
bad_input(readers_schedule_dup_key 1 calibrate --schedule readers_schedule_dup_key.json ":6:52: duplicate key 'steps[1].rate_dps' (first at line 6, column 20): a key may appear only once in an object")
bad_input(readers_schedule_dup_top 1 calibrate --schedule readers_schedule_dup_top.json ":1:47: duplicate key 'version' (first at line 1, column 33)")
bad_input(readers_schedule_dup_escaped 1 calibrate --schedule readers_schedule_dup_escaped.json ":1:62: duplicate key 'settle_s' (first at line 1, column 47)")
bad_input(readers_cal_dup_key 1 apply --calibration readers_cal_dup_key.json ":2:2: duplicate key 'M' (first at line 1, column 50): a key may appear only once in an object")
readers_bad(readers_truth_dup_key 1 impact --model readers_truth_dup_key.json ":1:107: duplicate key 'bias_dps' (first at line 1, column 84)" --rate-dps 100,0,0)
readers_bad(readers_budget_dup_key 1 budget --input readers_budget_dup_key.json ":1:47: duplicate key 'shelf_width_mm' (first at line 1, column 26)" --out catalogue_readers_budget_dup_key.out)
readers_bad(readers_budget_dup_key_toml 1 budget --input readers_budget_dup_key.toml ":3:18: invalid TOML: Error while parsing key-value pair: cannot redefine existing integer 'shelf_width_mm'" --out catalogue_readers_budget_dup_key_toml.out)
readers_bad(readers_allan_json_dup_key 1 report --allan readers_allan_dup_key.json ":1:60: duplicate key 'channels' (first at line 1, column 44)" --out catalogue_readers_allan_json_dup_key.out)
imualign_cli_test(NAME catalogue.readers_truth_dup_key_calibrate EXIT 1 DEPENDS simulate.default
  ARGS calibrate --log sim_default.csv --schedule ${six} --truth ${cat_dir}/readers_truth_dup_key.json --out catalogue_readers_truth_dup_key_calibrate.out
  STDERR_HAS "readers_truth_dup_key.json:1:107: duplicate key 'bias_dps'" MUST_NOT_EXIST catalogue_readers_truth_dup_key_calibrate.out)

# --- format, version and unknown keys.
bad_input(readers_schedule_unknown_key 1 calibrate --schedule readers_schedule_unknown_key.json ": settle: unknown key; the top level takes format, version, description, accel_dps2, settle_s, rest_s, site, steps")
bad_input(readers_schedule_unknown_step_key 1 calibrate --schedule readers_schedule_unknown_step_key.json ": steps[0].dwell: unknown key; steps[0] takes axis, rate_dps, dwell_s, label")
bad_input(readers_schedule_version_float 1 calibrate --schedule readers_schedule_version_float.json ": version: expected an integer (this build reads versions 1 to 1 of imualign-schedule), found 1.0")
bad_input(readers_schedule_version_huge 1 calibrate --schedule readers_schedule_version_huge.json ": version: expected an integer (this build reads versions 1 to 1 of imualign-schedule), found 1.2345678901234568e+29")
readers_bad(readers_model_wrong_format 1 impact --model readers_model_wrong_format.json ": format: expected \"imualign-truth\" (simulate --truth) or \"imualign-calibration\" (calibrate --out), found \"imualign-schedule\"" --rate-dps 100,0,0)
readers_bad(readers_model_no_format 1 impact --model readers_model_no_format.json ": format: expected \"imualign-truth\" (simulate --truth) or \"imualign-calibration\" (calibrate --out), found nothing" --rate-dps 100,0,0)

# --- Log columns: one table of quantities and units (io/column_units.hpp).
bad_input(readers_log_dup_column 1 calibrate --log readers_log_dup_column.csv ":1:38: header: column 'gyro_x_dps' appears twice (fields 2 and 5); a log names each column once")
bad_input(readers_apply_two_triads 1 apply --in readers_log_two_triads.csv ":1:38: header: channel gyro_x appears twice ('gyro_x_dps' and 'gyro_x_rad_s'); keep one triad of gyro columns in one unit")
bad_input(readers_log_two_times 1 calibrate --log readers_log_two_times.csv ":1:5: header: two time columns, 't_s' and 't_ms'; a log has one time column, t_s (seconds)")
bad_input(readers_log_time_ms_only 1 calibrate --log readers_log_time_ms_only.csv ":1: header: missing column 't_s' (time in seconds); expected a header like 't_s,gyro_x_dps,gyro_y_dps,gyro_z_dps' (rates in _dps or _rad_s), found 't_ms,gyro_x_dps,gyro_y_dps,gyro_z_dps'; column 't_ms' is read as time only when it is named t_s, in seconds (convert other units first)")
bad_input(readers_log_unit_mismatch 1 calibrate --log readers_log_unit_mismatch.csv ":1:38: header: column 'gyro_x_m_s2' names a gyro channel in a unit of specific force (m/s^2)")
readers_bad(readers_imu_two_accel 1 segment --log readers_imu_two_accel.csv ":1:77: header: channel accel_x appears twice ('accel_x_m_s2' and 'accel_x_g'); keep one triad of accelerometer columns in one unit" --out catalogue_readers_imu_two_accel.out)
readers_bad(readers_allan_two_times 1 allan --in readers_allan_two_times.csv ":1:5: header: two time columns, 't_s' and 'time_s'" --out catalogue_readers_allan_two_times.out)
readers_bad(readers_allan_t_ms 1 allan --in readers_allan_t_ms.csv ":1:1: column 't_ms': time is read only from a column named t_s, in seconds" --out catalogue_readers_allan_t_ms.out)
readers_bad(readers_allan_mag_column 1 allan --in readers_allan_mag.csv ":1:2: column 'mag_x_g': 'mag_x' is not a gyro or accelerometer channel (a unit suffix alone does not make one: mag_x_g is in gauss, not g)" --columns mag_x_g --out catalogue_readers_allan_mag_column.out)
# A column of another quantity with a unit-like suffix is not analysed: only gyro_x is.
imualign_cli_test(NAME catalogue.readers_allan_mag_ignored
  ARGS allan --in ${cat_dir}/readers_allan_mag.csv --out readers_allan_mag_ignored.csv
  STDERR_HAS "1 channel(s)" MUST_EXIST readers_allan_mag_ignored.csv)

# --- Metadata that contradicts the data.
bad_input(readers_log_rate_vs_header 1 calibrate --log readers_log_rate_vs_header.csv ":4:1: column 't_s': the time stamps give 10 Hz (median step 0.1 s) but the header states sample_rate_hz=100 (more than 2 % apart). Fix the header or the time column")
bad_input(readers_log_ms_with_header 1 calibrate --log readers_log_ms_with_header.csv ":4:1: column 't_s': the time stamps give 0.1 Hz (median step 10 s) but the header states sample_rate_hz=100 (more than 2 % apart); are the time stamps in milliseconds? t_s is in seconds")
bad_input(readers_log_ms 1 calibrate --log readers_log_ms.csv ":3:1: column 't_s': the median time step is 10 s (0.1 Hz), slower than any inertial log (at most 1 s); are the time stamps in milliseconds? t_s is in seconds")
bad_input(readers_log_bad_metadata 1 calibrate --log readers_log_bad_metadata.csv ": header comment 'range_dps=450dps': expected a number, found '450dps'")
bad_input(readers_log_metadata_twice 1 calibrate --log readers_log_metadata_twice.csv ": header comment: 'sample_rate_hz' is given twice (100 and 200); a log states its metadata once")
readers_bad(readers_allan_rate_header 1 allan --in readers_allan_rate_header.csv ":3:1: column 't_s': the time stamps give 100 Hz but the header states sample_rate_hz=200" --out catalogue_readers_allan_rate_header.out)
imualign_cli_test(NAME catalogue.readers_allan_flag_vs_header EXIT 1
  ARGS allan --in ${cat_dir}/readers_allan_no_time_header.csv --sample-rate-hz 200 --out catalogue_readers_allan_flag_vs_header.out
  STDERR_HAS "--sample-rate-hz 200 disagrees with the header of" MUST_NOT_EXIST catalogue_readers_allan_flag_vs_header.out)

# --- Number syntax: one strict reader (io/number.hpp) for files and flags.
bad_input(readers_log_plus 1 calibrate --log readers_log_plus.csv ":3:6: column 'gyro_x_dps': expected a number, found '+0.1' (no leading '+': write 0.1)")
bad_input(readers_apply_plus 1 apply --in readers_log_plus.csv ":3:6: column 'gyro_x_dps': expected a number, found '+0.1' (no leading '+': write 0.1)")
bad_input(readers_apply_hex 1 apply --in readers_log_hex.csv ":3:10: column 'gyro_y_dps': expected a number, found '0x10' (hexadecimal numbers are not accepted: write decimal)")
bad_input(readers_log_infinity 1 calibrate --log readers_log_infinity.csv ":3:14: column 'gyro_z_dps': expected a finite number, found 'Infinity'")
readers_bad(readers_allan_plus 1 allan --in readers_allan_plus.csv ":7:6: column 'gyro_x_dps': expected a number, found '+0.1'" --out catalogue_readers_allan_plus.out)
bad_input(readers_seg_samples_float 1 calibrate --segments-table readers_seg_samples_float.csv ":2:14: column 'samples': expected an integer, found '5.5'" --method angle)
bad_input(readers_seg_index_huge 1 calibrate --segments-table readers_seg_index_huge.csv ":2:1: column 'index': expected an integer from 0 to 9223372036854775807, found '99999999999999999999'" --method angle)
readers_bad(readers_imucal_big_sample 1 calibrate-accel --imucal readers_imucal_big_sample.csv ":2:5: column 'samples': expected an integer from 0 to 9223372036854775807, found '99999999999999999999'" --sample-rate-hz 100)
readers_bad(readers_imucal_float_sample 1 calibrate-accel --imucal readers_imucal_float_sample.csv ":2:5: column 'samples': expected an integer, found '1.5'" --sample-rate-hz 100)
function(readers_flag name exit_code message)
  imualign_cli_test(NAME catalogue.${name} EXIT ${exit_code} ARGS ${ARGN} --out catalogue_${name}.out
    STDERR_HAS "${message}" MUST_NOT_EXIST catalogue_${name}.out)
endfunction()
readers_flag(readers_flag_vector_plus 1 "--bias-dps: expected three comma-separated numbers like 1,0,0; found '+1,0,0' (expected a number, found '+1' (no leading '+': write 1))" simulate --schedule ${six} --bias-dps +1,0,0)
readers_flag(readers_flag_vector_nan 1 "--bias-dps: expected three comma-separated numbers like 1,0,0; found '1,0,nan' (expected a finite number, found 'nan')" simulate --schedule ${six} --bias-dps 1,0,nan)
readers_flag(readers_flag_vector_empty 1 "found '1,,0' (empty field, expected a number)" simulate --schedule ${six} --bias-dps 1,,0)
readers_flag(readers_flag_vector_trailing_comma 1 "--bias-dps: expected three comma-separated numbers like 1,0,0; found '1,0,0,'" simulate --schedule ${six} --bias-dps 1,0,0,)
readers_flag(readers_flag_hex 2 "--sample-rate-hz: expected a number, found '0x10' (hexadecimal numbers are not accepted: write decimal)" simulate --schedule ${six} --sample-rate-hz 0x10)
readers_flag(readers_flag_plus 2 "--sample-rate-hz: expected a number, found '+100' (no leading '+': write 100)" simulate --schedule ${six} --sample-rate-hz +100)
readers_flag(readers_flag_nan 2 "--arw-deg-rthr: expected a finite number, found 'nan'" simulate --schedule ${six} --arw-deg-rthr nan)
readers_flag(readers_flag_int_hex 2 "--seed: expected a number, found '0x10' (hexadecimal numbers are not accepted: write decimal)" simulate --schedule ${six} --seed 0x10)
readers_flag(readers_flag_int_exponent 2 "--samples: expected an integer, found '1e5'" budget --package-width-mm 44 --samples 1e5)
imualign_cli_test(NAME catalogue.readers_flag_limit_minus_inf EXIT 1 ARGS allowable --rate-dps 0,0,30 --error-limit-dps 1,1,-inf
  STDERR_HAS "--error-limit-dps: expected three comma-separated numbers like 1,0,0; found '1,1,-inf' (expected a finite number, found '-inf')")

# --- Plausibility: units against gravity, raw counts, gravity flag, output size.
readers_bad(readers_imu_accel_in_g 1 field-calibrate --log readers_imu_accel_in_g.csv ":2: columns accel_*_m_s2: the median |f| is 1.001 m/s^2, 0.1021 of gravity (9.807 m/s^2); an accelerometer at rest or moved by hand reads |f| within 20 % of g: the values look like g (name the columns accel_x_g, accel_y_g, accel_z_g)" --out catalogue_readers_imu_accel_in_g.out)
readers_bad(readers_imu_accel_in_mg 1 segment --log readers_imu_accel_in_mg.csv ":2: columns accel_*_g: the median |f| is 9811 m/s^2, 1000 of gravity (9.807 m/s^2); an accelerometer at rest or moved by hand reads |f| within 20 % of g: the values look like mg (name the columns accel_x_mg, accel_y_mg, accel_z_mg)" --out catalogue_readers_imu_accel_in_mg.out)
readers_bad(readers_imu_accel_not_g 1 segment --log readers_imu_accel_not_g.csv ":2: columns accel_*_m_s2: the median |f| is 3.122 m/s^2, 0.3184 of gravity (9.807 m/s^2); an accelerometer at rest or moved by hand reads |f| within 20 % of g: the values are neither m/s^2, g nor mg (raw counts, 3.122 per g?)" --out catalogue_readers_imu_accel_not_g.out)
readers_bad(readers_imu_accel_counts 1 segment --log readers_imu_accel_counts.csv ":2: column 'accel_x_m_s2': every accelerometer value of the 60 rows is a whole number (largest 4100): these look like raw sensor counts, not the unit the column names" --out catalogue_readers_imu_accel_counts.out)
bad_input(readers_log_gyro_counts 1 calibrate --log readers_log_counts.csv ":2: column 'gyro_x_dps': every gyro value of the 60 rows is a whole number (largest 4): these look like raw sensor counts, not the unit the column names")
readers_flag(readers_gravity_98 2 "--gravity-m-s2: 98.1 m/s^2 is outside [9.7, 9.9], the gravity anywhere on Earth's surface (cm/s^2 or 10 x? about 9.8 m/s^2 is meant); give --allow-unusual-gravity if it is meant" field-calibrate --log ${cat_dir}/imu_tiny.csv --gravity-m-s2 98.1)
readers_flag(readers_gravity_in_g 2 "--gravity-m-s2: 1 m/s^2 is outside [9.7, 9.9], the gravity anywhere on Earth's surface (gravity in g? write it in m/s^2, about 9.8)" calibrate-accel --log ${cat_dir}/imu_tiny.csv --gravity-m-s2 1)
readers_bad(readers_simulate_huge 1 simulate --schedule readers_schedule_huge.json ": the schedule lasts 1e+09 s; at 2000 Hz the log would be about 1.38e+08 MB, more than --max-output-mb 2000 (check the schedule's dwell_s, or raise the limit)" --out catalogue_readers_simulate_huge.out)
readers_flag(readers_simulate_limit 1 "six_position_100dps.json: the schedule lasts 85 s; at 2000 Hz the log would be about 10.37 MB, more than --max-output-mb 1" simulate --schedule ${six} --max-output-mb 1)
# The flags that raise the limits pass.
imualign_cli_test(NAME catalogue.readers_simulate_limit_raised
  ARGS simulate --schedule ${six} --sample-rate-hz 100 --max-output-mb 1 --out readers_simulate_limit_raised.csv
  MUST_EXIST readers_simulate_limit_raised.csv)
imualign_cli_test(NAME catalogue.readers_gravity_allowed EXIT 1
  ARGS field-calibrate --log ${cat_dir}/imu_tiny.csv --gravity-m-s2 3.71 --allow-unusual-gravity --out catalogue_readers_gravity_allowed.out
  STDERR_HAS "the median |f| is 9.8 m/s^2, 2.642 of gravity (3.71 m/s^2)" MUST_NOT_EXIST catalogue_readers_gravity_allowed.out)

# --- The format line of text files ("# imualign-log v1", "# imualign-segments v1").
bad_input(readers_log_wrong_format 1 calibrate --log readers_log_wrong_format.csv ": header comment: this is an 'imualign-segments' file; expected imualign-log or imualign-imu")
bad_input(readers_log_future_version 1 apply --in readers_log_future_version.csv ": header comment: 'imualign-log v2': this build reads versions 1 to 1 of imualign-log")
bad_input(readers_seg_future_version 1 calibrate --segments-table readers_seg_future_version.csv ": header comment: 'imualign-segments v2': this build reads versions 1 to 1 of imualign-segments" --method angle)

# --- apply streams the log but accepts exactly what the loading readers accept (the fuzz
# invariant of fuzz_gyro_log): the same sample-rate and raw-count checks, same messages.
bad_input(apply_log_ms 1 apply --in readers_log_ms.csv ":3:1: column 't_s': the median time step is 10 s (0.1 Hz), slower than any inertial log (at most 1 s); are the time stamps in milliseconds? t_s is in seconds")
bad_input(apply_log_rate_vs_header 1 apply --in readers_log_rate_vs_header.csv ":4:1: column 't_s': the time stamps give 10 Hz (median step 0.1 s) but the header states sample_rate_hz=100 (more than 2 % apart). Fix the header or the time column")
bad_input(apply_log_gyro_counts 1 apply --in readers_log_counts.csv ":2: column 'gyro_x_dps': every gyro value of the 60 rows is a whole number (largest 4): these look like raw sensor counts, not the unit the column names")

# --- The truth file (simulate --truth) has one strict reader (io::read_truth_file): a
# misspelt noise key is refused where calibrate --truth and impact --model read it.
imualign_cli_test(NAME catalogue.readers_truth_unknown_key_calibrate EXIT 1 DEPENDS simulate.default
  ARGS calibrate --log sim_default.csv --schedule ${six} --truth ${cat_dir}/readers_truth_unknown_key.json --out catalogue_readers_truth_unknown_key_calibrate.out
  STDERR_HAS "readers_truth_unknown_key.json: noise.bias_instabilty_deg_h: unknown key; noise takes arw_deg_rthr, bias_instability_deg_h, rrw_deg_h_rthr, lsb_dps, range_dps"
  MUST_NOT_EXIST catalogue_readers_truth_unknown_key_calibrate.out)
readers_bad(readers_truth_unknown_key 1 impact --model readers_truth_unknown_key.json ": noise.bias_instabilty_deg_h: unknown key" --rate-dps 100,0,0)

# --- A count beyond its range is refused before any cast (fuzz_budget_input: samples =
# 100005e100 was converted to size_t, undefined behaviour).
readers_bad(readers_budget_samples_huge 1 budget --input readers_budget_samples_huge.toml ": samples: expected a whole number from 100 to 1000000000, found 2000000000" --out catalogue_readers_budget_samples_huge.out)
