target_sources(wheelset_lib PRIVATE error.cpp spline.cpp atomic_file.cpp warning.cpp interrupt.cpp)
