# imualign allan: the one-sigma confidence erf(1/sqrt(2)) is said on stderr and in the JSON.
imualign_cli_test(NAME stable32.one_sigma_said
  ARGS allan --in allan_static.csv --columns gyro_z_dps --taus octave --json --out stable32_curve.csv
  STDOUT "\"confidence\": 0\\.682689492137[0-9]*,.*\"confidence_note\": \"two-sided one sigma, erf\\(1/sqrt\\(2\\)\\) = 0\\.6826894921"
  STDERR_HAS "bounds at two-sided confidence 0.6826894921 (1 sigma, erf(1/sqrt(2))"
  MUST_EXIST stable32_curve.csv DEPENDS allan.make_static_log)
# The total family through the CLI: a curve, bounds not computed (0), TTOTDEV in angle units.
imualign_cli_test(NAME stable32.mtotdev_curve
  ARGS allan --in allan_static.csv --columns gyro_z_dps --estimator mtotdev --taus 0.01,0.1,1 --quiet
  STDOUT "^# imualign-allan-curve v1 estimator=mtotdev units=display\ntau_s,m,gyro_z_n,gyro_z_alpha,gyro_z_edf,gyro_z_mtotdev_deg_h,gyro_z_lo_deg_h,gyro_z_hi_deg_h\n0\\.01,1,60000,0,0,[0-9.e+-]+,0,0\n0\\.1,10,59973,"
  DEPENDS allan.make_static_log)
imualign_cli_test(NAME stable32.ttotdev_angle_unit
  ARGS allan --in allan_static.csv --columns gyro_z_dps --estimator ttotdev --taus 0.1 --quiet
  STDOUT "gyro_z_ttotdev_deg,"
  DEPENDS allan.make_static_log)
imualign_cli_test(NAME stable32.htotdev_curve
  ARGS allan --in allan_static.csv --columns gyro_z_dps --estimator htotdev --taus 0.01,0.1 --quiet
  STDOUT "\n0\\.01,1,59999,0,0,[0-9.e+-]+,0,0\n0\\.1,10,59972,"
  DEPENDS allan.make_static_log)
