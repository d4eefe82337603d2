target_sources(wheelset_lib PRIVATE integrator.cpp method_choice.cpp nonlinear.cpp simulate.cpp simulate_elastic.cpp)
