target_sources(wheelset_unit_tests PRIVATE cli_contact_test.cpp cli_steady_test.cpp cli_geometry_case_test.cpp cli_sweep_test.cpp
  cli_cache_test.cpp cli_interrupt_test.cpp)
