# apply checks the accelerometer columns it corrects against gravity, as the IMU log reader
# does (io::check_accel_samples_against_gravity on the first 4097 rows): a log in g under
# _m_s2 names is refused with the unit its values look like; --skip-gravity-check passes a
# log under sustained acceleration.
imualign_cli_test(NAME catalogue.apply_accel_g_as_m_s2 EXIT 1
  ARGS apply --calibration ${cat_dir}/spine_cal_imu.json --in ${cat_dir}/gravity_accel_g_as_m_s2.csv --out catalogue_apply_accel_g_as_m_s2.out
  STDERR_HAS "gravity_accel_g_as_m_s2.csv:2: columns accel_*_m_s2: the median |f| is 1 m/s^2, 0.102 of gravity (9.807 m/s^2); an accelerometer at rest or moved by hand reads |f| within 20 % of g: the values look like g (name the columns accel_x_g, accel_y_g, accel_z_g); if the log holds a sustained acceleration (a centrifuge, a launch), skip the check (apply --skip-gravity-check)"
  MUST_NOT_EXIST catalogue_apply_accel_g_as_m_s2.out)
imualign_cli_test(NAME catalogue.apply_accel_skip_gravity_check EXIT 0
  ARGS apply --calibration ${cat_dir}/spine_cal_imu.json --in ${cat_dir}/gravity_accel_g_as_m_s2.csv --out catalogue_apply_accel_skip_gravity_check.csv --skip-gravity-check -q
  MUST_EXIST catalogue_apply_accel_skip_gravity_check.csv)
