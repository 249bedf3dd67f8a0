# Bad-input catalogue, issue 11 item 4 (helper "writers"): the result files' one strict
# reader each (io/allan_json.hpp, io/budget_json.hpp) refuses, at every consumer, a key it
# does not know, a unit that does not fit and a version it does not read. Inputs are
# tests/cli/catalogue/writers_*: real outputs of allan and budget with one edit each.
function(writers_bad name exit_code command flag file message)
  imualign_cli_test(NAME catalogue.${name} EXIT ${exit_code}
    ARGS ${command} ${flag} ${cat_dir}/${file} ${ARGN}
    STDERR_HAS "${file}${message}" MUST_NOT_EXIST catalogue_${name}.out)
endfunction()

writers_bad(writers_allan_unknown_key 1 report --allan writers_allan_unknown_key.json
  ": channels[0].noise_terms.arw_rad_rts.unit: unknown key; channels[0].noise_terms.arw_rad_rts takes value, sigma, at_bound"
  --out catalogue_writers_allan_unknown_key.out)
writers_bad(writers_allan_display_unit_in_si 1 export --noise writers_allan_display_unit_in_si.json
  ": channels[0].deviation_unit: expected rad_s or rad for a gyro channel in SI units, found \"deg_h\""
  --calibration ${IMUALIGN_SOURCE}/tests/runtime/data/cal_v1.json --format kalibr --out catalogue_writers_allan_display_unit_in_si.out)
writers_bad(writers_budget_v99 1 impact --budget writers_budget_v99.json
  ": version: this build reads versions 1 to 1 of imualign-budget" --rate-dps 0,0,100)
writers_bad(writers_budget_unknown_key 1 report --budget writers_budget_unknown_key.json
  ": gyros.x.rss_rad: unknown key; gyros.x takes mount_worst_deg, worst_case_deg, rss_deg, monte_carlo_mount, monte_carlo_total"
  --out catalogue_writers_budget_unknown_key.out)
