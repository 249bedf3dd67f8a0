# Issue 5 commands: field-calibrate, calibrate-accel, segment. Tests on ../shared/data are
# always registered; without the data they are reported as skipped (REQUIRES).
imualign_cli_test(NAME field.help ARGS field-calibrate --help STDOUT "hand-held.*--rebuild-time.*Example")
imualign_cli_test(NAME field.no_input ARGS field-calibrate EXIT 1 STDERR "give --log, or --imu-tk-acc with --imu-tk-gyro")
set(t265 ${IMUALIGN_SHARED_DATA}/imu_tk_t265)
  # Static detection with the gyro test (issue 13, E67) and the threshold choice (E65) keep
  # 44 intervals at multiplier 7 (13.6 s of accelerometer-quiet windows turn faster than
  # 0.2 deg/s); on them both fits meet gravity better (rms(|a| - g): ours 0.0168, imu_tk's
  # 0.0170, against 0.018x and 0.0185 on the accelerometer-only intervals).
  imualign_cli_test(NAME field.t265_vs_imu_tk
    REQUIRES ${t265}/t265_acc.mat ${t265}/t265_gyr.mat
    ARGS field-calibrate --imu-tk-acc ${t265}/t265_acc.mat --imu-tk-gyro ${t265}/t265_gyr.mat --rebuild-time
         --gravity-m-s2 9.8016 --compare-imu-tk-acc ${t265}/t265_test_imu_acc.calib
         --compare-imu-tk-gyro ${t265}/t265_test_imu_gyro.calib --out field_t265.json
    EXIT 3
    STDOUT "static intervals.*imualign +rms\\(\\|a\\| - g\\) 0\\.0168.*rms 0\\.[0-9]+ deg.*imu_tk +rms\\(\\|a\\| - g\\) 0\\.0170.*rms 1\\.7.*accelerometer: SUSPECT: chi2.*gyro: SUSPECT: chi2.*time rebuilt"
    STDERR "field-calibrate: the result is SUSPECT \\(exit code 3\\)"
    MUST_EXIST field_t265.json)
  # The T265's pose means scatter 0.006 m/s^2, its moves 0.15 deg and its gyro bias 5e-4
  # rad/s beyond white noise (docs/trust.md, docs/field.md): accepted as model error, the
  # same log passes the residual checks.
  imualign_cli_test(NAME field.t265_model_error_accepted
    REQUIRES ${t265}/t265_acc.mat ${t265}/t265_gyr.mat
    ARGS field-calibrate --imu-tk-acc ${t265}/t265_acc.mat --imu-tk-gyro ${t265}/t265_gyr.mat --rebuild-time
         --gravity-m-s2 9.8016 --accel-model-error-m-s2 0.006 --gyro-model-error-deg 0.15 --gyro-bias-model-error-rad-s 5e-4
    STDOUT "accelerometer: chi2 [0-9.]+ for 35 degrees of freedom, p = [0-9.e-]+: the residuals are consistent with the noise of the pose means and a model error of 0\\.006 m/s\\^2\n  gyro: chi2 [0-9.]+ for 77 degrees of freedom.*consistent.*model error of 0\\.15 deg; bias between the static intervals: chi2 [0-9.]+ for 43 degrees of freedom on axis [xyz], p = [0-9.e-]+: the residuals are consistent with the white noise of each interval's mean and a bias model error of 0\\.0005 rad/s")
  imualign_cli_test(NAME field.t265_coarse_time_refused
    REQUIRES ${t265}/t265_acc.mat ${t265}/t265_gyr.mat
    ARGS field-calibrate --imu-tk-acc ${t265}/t265_acc.mat --imu-tk-gyro ${t265}/t265_gyr.mat --out field_bad.json
    EXIT 1 STDERR "t265_acc.mat.*:3:1: column 't_s': time must increase strictly.*repeated time stamp.*--rebuild-time"
    MUST_NOT_EXIST field_bad.json)
  imualign_cli_test(NAME segment.t265
    REQUIRES ${t265}/t265_acc.mat ${t265}/t265_gyr.mat
    ARGS segment --imu-tk-acc ${t265}/t265_acc.mat --imu-tk-gyro ${t265}/t265_gyr.mat --rebuild-time
    STDOUT "index,kind,label,t_begin_s.*\n2,static,")
set(imucal ${IMUALIGN_SHARED_DATA}/imucal)
  imualign_cli_test(NAME accel.imucal_ferraris
    REQUIRES ${imucal}/annotated_session.csv
    ARGS calibrate-accel --imucal ${imucal}/annotated_session.csv --sample-rate-hz 204.8 --gravity-m-s2 9.81
    STDOUT "K_a\n +208\\.5456726376261.*b_g +1\\.96068620443173.*residual check: not tested: the Ferraris closed form")
# Issue 13 item 6: the threshold search says how many poses it found, kept and dropped, and why.
  imualign_cli_test(NAME field.t265_pose_accounting
    REQUIRES ${t265}/t265_acc.mat ${t265}/t265_gyr.mat
    ARGS field-calibrate --imu-tk-acc ${t265}/t265_acc.mat --imu-tk-gyro ${t265}/t265_gyr.mat --rebuild-time
         --gravity-m-s2 9.8016 --json
    EXIT 3
    STDOUT "\"pose_accounting\": {\n +\"found\": 49,\n +\"kept\": 44,\n +\"dropped_too_short\": 5,.*\"reason\": \"too short\".*\"threshold_trials\": \\[\n +{\n +\"multiplier\": 2"
    STDERR "field-calibrate: threshold multiplier 7, poses found 49, kept 44, dropped 5 \\(5 too short, 0 not static enough, 0 residual inconsistent\\)\nfield-calibrate: gyro bias 0\\.00358 -0\\.00173 -0\\.00357 rad/s \\+/- 0\\.0003 0\\.00046 1\\.2e-05 \\(drift between the static intervals included\\)")
# The bias drift of the T265 (5e-4 rad/s, white-noise sigma 2.5e-5) is flagged, not passed silently.
  imualign_cli_test(NAME field.t265_bias_drift_flagged
    REQUIRES ${t265}/t265_acc.mat ${t265}/t265_gyr.mat
    ARGS field-calibrate --imu-tk-acc ${t265}/t265_acc.mat --imu-tk-gyro ${t265}/t265_gyr.mat --rebuild-time
         --gravity-m-s2 9.8016 --accel-model-error-m-s2 0.006 --gyro-model-error-deg 0.15
    EXIT 3
    STDOUT "gyro: chi2 [0-9.]+ for 77 degrees of freedom, p = [0-9.e-]+: the residuals are consistent with the accelerometer and gyro noise over each move and a model error of 0\\.15 deg; bias between the static intervals: SUSPECT: chi2 [0-9.e+]+ for 43 degrees of freedom.*note: SUSPECT: bias: .*the gyro bias drifts between the static intervals")
