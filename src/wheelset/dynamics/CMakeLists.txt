target_sources(wheelset_lib PRIVATE contact_automaton.cpp geometry_source.cpp impact.cpp model.cpp table_geometry.cpp)
