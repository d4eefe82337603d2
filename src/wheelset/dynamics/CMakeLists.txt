target_sources(wheelset_lib PRIVATE geometry_source.cpp model.cpp table_geometry.cpp)
