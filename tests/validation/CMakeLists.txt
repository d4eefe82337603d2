target_sources(wheelset_validation_tests PRIVATE
  geometry_en15302_test.cpp
  fastsim_contact_validation_test.cpp
  fastsim_exact_test.cpp
)
