target_sources(imualign_design PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/input_file.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/mount_budget.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/impact.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/allowable.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/planner.cpp
)
