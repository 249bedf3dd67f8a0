target_sources(imualign PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/csv.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/number.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/column_units.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/gyro_log.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/imu_log.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/atomic_file.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sha256.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/json.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/schedule_file.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/model_json.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/calibration_file.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/correct_log.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/segment_table.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/c_header.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/imu_intrinsics.cpp
)
