# imualign allan: the one-sigma confidence erf(1/sqrt(2)) is said on stderr and in the JSON.
imualign_cli_test(NAME stable32.one_sigma_said
  ARGS allan --in allan_static.csv --columns gyro_z_dps --taus octave --json --out stable32_curve.csv
  STDOUT "\"confidence\": 0\\.682689492137[0-9]*,.*\"confidence_note\": \"two-sided one sigma, erf\\(1/sqrt\\(2\\)\\) = 0\\.6826894921"
  STDERR_HAS "bounds at two-sided confidence 0.6826894921 (1 sigma, erf(1/sqrt(2))"
  MUST_EXIST stable32_curve.csv DEPENDS allan.make_static_log)
