target_sources(wheelset_unit_tests PRIVATE toml_reader_test.cpp case_file_test.cpp case_geometry_test.cpp table_cache_test.cpp
  series_sink_test.cpp csv_number_test.cpp)
