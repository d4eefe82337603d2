target_sources(wheelset_lib PRIVATE toml_reader.cpp run_output.cpp case_file.cpp case_geometry.cpp)
