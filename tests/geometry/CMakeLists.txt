target_sources(wheelset_unit_tests PRIVATE
  cone_knife_edge_test.cpp
  contact_table_test.cpp
  circular_and_side_test.cpp
  cli_geometry_test.cpp
  clearance_test.cpp
)
