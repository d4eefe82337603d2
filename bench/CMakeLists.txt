add_executable(wheelset_bench contact_bench.cpp dynamics_bench.cpp geometry_bench.cpp io_bench.cpp)
target_link_libraries(wheelset_bench PRIVATE wheelset::wheelset benchmark::benchmark_main wheelset_warnings)
target_compile_definitions(wheelset_bench PRIVATE WHEELSET_CASES_DIR="${PROJECT_SOURCE_DIR}/cases")
target_compile_definitions(wheelset_bench PRIVATE WHEELSET_DATA_DIR="${WHEELSET_DATA_DIR}")
