# imualign report as command lines (issue 6; export: tests/cli/consumers.cmake). Fixtures: cal_default.json from
# cli.calibrate.default, budget_case1.json from cli.budget.json_out.
set(rt_cal ${IMUALIGN_SOURCE}/tests/runtime/data/cal_v1.json)
imualign_cli_test(NAME report.help ARGS report --help STDOUT "deg/h.*deg.*Example")
imualign_cli_test(NAME report.calibration_budget DEPENDS calibrate.default budget.json_out
  ARGS report --calibration cal_default.json --budget budget_case1.json --axis-to-frame-limit-deg 1 --out report_cli.html
  STDERR "report: wrote report_cli.html \\(calibration budget\\)" MUST_EXIST report_cli.html)
imualign_cli_test(NAME report.nothing ARGS report --out report_none.html EXIT 1
  STDERR "nothing to report" MUST_NOT_EXIST report_none.html)
imualign_cli_test(NAME report.bad_budget ARGS report --budget ${rt_cal} --out report_bad.html EXIT 1
  STDERR "format: expected 'imualign-budget'|imualign-budget" MUST_NOT_EXIST report_bad.html)
