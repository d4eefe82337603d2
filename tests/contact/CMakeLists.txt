target_sources(wheelset_unit_tests PRIVATE
  hertz_test.cpp
  fast_coefficients_test.cpp
  kalker_test.cpp
  creep_law_contract_test.cpp
  polach_test.cpp
  fastsim_test.cpp
  allocation_counter.cpp
)
