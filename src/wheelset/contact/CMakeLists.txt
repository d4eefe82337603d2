target_sources(wheelset_lib PRIVATE
  elastic.cpp
  hertz.cpp
  kalker.cpp
  creep_law.cpp
  polach.cpp
  fastsim.cpp
)
# FASTSIM's vector and scalar marches give the same bits only if no compiler fuses a * b + c (docs/creep_laws.md §4;
# x86-64's baseline has no FMA, other targets may).
set_source_files_properties(fastsim.cpp TARGET_DIRECTORY wheelset_lib PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
