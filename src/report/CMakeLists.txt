target_sources(imualign_report PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/svg_plot.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/report.cpp
)
