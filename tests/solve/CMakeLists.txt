target_sources(wheelset_unit_tests PRIVATE integrator_test.cpp integrator_reuse_test.cpp simulate_extrema_test.cpp
                                          method_choice_test.cpp)
