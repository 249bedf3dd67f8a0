# imualign simulate
imualign_cli_test(NAME simulate.help ARGS simulate --help STDOUT "deg/sqrt\\(h\\).*Example")
imualign_cli_test(NAME simulate.default
  ARGS simulate --schedule ${IMUALIGN_SOURCE}/examples/schedules/six_position_100dps.json --seed 3 --out sim_default.csv --truth sim_default_truth.json
  STDERR "170001 samples" MUST_EXIST sim_default_truth.json)
imualign_cli_test(NAME simulate.missing_schedule ARGS simulate --schedule does_not_exist.json EXIT 2 STDERR_HAS "--schedule: File does not exist: does_not_exist.json")
imualign_cli_test(NAME simulate.unknown_flag ARGS simulate --schedule ${IMUALIGN_SOURCE}/examples/schedules/six_position_100dps.json --bogus
  EXIT 2 STDERR_HAS "The following argument was not expected: --bogus")
imualign_cli_test(NAME simulate.bad_vector
  ARGS simulate --schedule ${IMUALIGN_SOURCE}/examples/schedules/six_position_100dps.json --bias-dps 1,2 --out sim_bad.csv
  EXIT 1 STDERR "--bias-dps: expected three comma-separated numbers" MUST_NOT_EXIST sim_bad.csv)
imualign_cli_test(NAME no_command EXIT 2 STDERR_HAS "A subcommand is required")
