add_executable(imualign_cli
  main.cpp
  cli_util.cpp
  cmd_simulate.cpp
  cmd_calibrate.cpp
  calibrate_report.cpp
  calibrate_angle_rigid.cpp
  calibrate_output.cpp
  cmd_combine.cpp
  cmd_apply.cpp
  cmd_budget.cpp
  cmd_impact.cpp
  cmd_allowable.cpp
  cmd_plan.cpp
  cmd_accel.cpp
  cmd_field.cpp
  cmd_segment.cpp
  cmd_report.cpp
  cmd_export.cpp
  cmd_allan.cpp
)
set_target_properties(imualign_cli PROPERTIES OUTPUT_NAME imualign RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(imualign_cli PRIVATE imualign::imualign imualign_warnings CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
