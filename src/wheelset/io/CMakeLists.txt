target_sources(wheelset_lib PRIVATE toml_reader.cpp toml_impl.cpp run_output.cpp case_file.cpp case_geometry.cpp contact_table_file.cpp
  annotated_text.cpp profile_file.cpp run_case.cpp sweep.cpp irregularity_file.cpp table_cache.cpp series_sink.cpp csv_number.cpp
  analyses.cpp)
