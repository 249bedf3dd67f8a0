# imualign report and export as command lines (issue 6). Fixtures: cal_default.json from
# cli.calibrate.default, budget_case1.json from cli.budget.json_out.
set(rt_cal ${IMUALIGN_SOURCE}/tests/runtime/data/cal_v1.json)
imualign_cli_test(NAME report.help ARGS report --help STDOUT "deg/h.*deg.*Example")
imualign_cli_test(NAME export.help ARGS export --help STDOUT "deg/s.*rad/s.*Examples")
imualign_cli_test(NAME report.calibration_budget DEPENDS calibrate.default budget.json_out
  ARGS report --calibration cal_default.json --budget budget_case1.json --axis-to-frame-limit-deg 1 --out report_cli.html
  STDERR "report: wrote report_cli.html \\(calibration budget\\)" MUST_EXIST report_cli.html)
imualign_cli_test(NAME report.nothing ARGS report --out report_none.html EXIT 1
  STDERR "nothing to report" MUST_NOT_EXIST report_none.html)
imualign_cli_test(NAME report.bad_budget ARGS report --budget ${rt_cal} --out report_bad.html EXIT 1
  STDERR "format: expected 'imualign-budget'|imualign-budget" MUST_NOT_EXIST report_bad.html)
imualign_cli_test(NAME export.c_header ARGS export --calibration ${rt_cal} --format c-header --name fw_gyro
  STDOUT "static const float fw_gyro_A\\[3\\]\\[3\\] = \\{\\{0\\.99840027[0-9]*f.*fw_gyro_bias_dps\\[3\\].*#define FW_GYRO_CALIBRATION_F")
imualign_cli_test(NAME export.c_header_rad_s ARGS export --calibration ${rt_cal} --format c-header --unit rad_s
  STDOUT "imualign_gyro_bias_rad_s\\[3\\] = \\{0\\.0035")
imualign_cli_test(NAME export.openvins ARGS export --calibration ${rt_cal} --format openvins --update-rate-hz 500
  --gyro-noise-density 8.7e-5 STDOUT "%YAML:1.0.*gyroscope_noise_density: 8.7000000000000001e-05.*update_rate: 500.0.*model: \"kalibr\".*Tw:.*R_IMUtoGYRO:.*Ta:.*R_IMUtoACC:.*Tg:")
imualign_cli_test(NAME export.bad_format ARGS export --calibration ${rt_cal} --format matlab EXIT 2
  STDERR_HAS "--format: matlab not in {c-header,openvins}")
imualign_cli_test(NAME export.bad_name ARGS export --calibration ${rt_cal} --format c-header --name 9x --out bad.h
  EXIT 1 STDERR "not a C identifier" MUST_NOT_EXIST bad.h)
