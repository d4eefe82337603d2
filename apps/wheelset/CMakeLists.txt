add_executable(wheelset_cli
  main.cpp
  cmd_hertz.cpp
  cmd_creep.cpp
  cmd_geometry.cpp
  cmd_run.cpp
  cmd_stability.cpp
  cmd_steady.cpp
  cmd_limit_cycle.cpp
  cmd_bifurcation.cpp
  cmd_sweep.cpp
  cmd_cache.cpp
  ranges.cpp
  plot.cpp
)
set_target_properties(wheelset_cli PROPERTIES OUTPUT_NAME wheelset)
target_link_libraries(wheelset_cli PRIVATE wheelset::wheelset CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb wheelset_warnings)
target_compile_definitions(wheelset_cli PRIVATE WHEELSET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
install(TARGETS wheelset_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
