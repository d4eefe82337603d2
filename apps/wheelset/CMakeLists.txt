add_executable(wheelset_cli
  main.cpp
  heap.cpp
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
target_link_libraries(wheelset_cli PRIVATE wheelset::wheelset CLI11::CLI11 nlohmann_json::nlohmann_json wheelset_warnings)
target_compile_definitions(wheelset_cli PRIVATE WHEELSET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The C++ runtime linked in (GCC; the sanitizer build, clang's, keeps it shared): with no other C++ shared library
# left, loading libstdc++.so was most of what the process start cost beyond the C library's own (--version 7.4 ->
# 4.5 ms CPU, bench/README.md, session 12). A fully static binary (-static) started slower, 5.8 ms.
target_link_options(wheelset_cli PRIVATE $<$<CXX_COMPILER_ID:GNU>:-static-libstdc++ -static-libgcc>)
install(TARGETS wheelset_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
