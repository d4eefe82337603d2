# Fuzz targets (clang's libFuzzer, Debian's clang + libclang-rt-dev), built by the sanitizer preset `asan`, whose
# whole build carries -fsanitize=fuzzer-no-link: the library is coverage-instrumented and runs under ASan + UBSan.
# ctest (label "fuzz") runs each target for WHEELSET_FUZZ_SECONDS from its seed corpus (fuzz/corpus/<target>:
# the shipped files), and every input kept in fuzz/regressions/<target> (crashes found, fixed) once.
set(WHEELSET_FUZZ_SECONDS 20 CACHE STRING "seconds of fuzzing per target in the fuzz tests")
foreach(target case profile contact_table irregularity ranges)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE wheelset::wheelset wheelset_warnings)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  set(work "${CMAKE_CURRENT_BINARY_DIR}/work/${target}")
  file(MAKE_DIRECTORY "${work}/corpus" "${work}/artifacts")
  add_test(NAME fuzz_${target}
    COMMAND fuzz_${target} -max_total_time=${WHEELSET_FUZZ_SECONDS} -print_final_stats=1 -timeout=10 -rss_limit_mb=2048
            -artifact_prefix=${work}/artifacts/ "${work}/corpus" "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target}")
  set_tests_properties(fuzz_${target} PROPERTIES LABELS fuzz TIMEOUT 600)
  set(kept "${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target}")
  if(EXISTS "${kept}")
    add_test(NAME fuzz_${target}_regressions COMMAND fuzz_${target} -runs=0 "${kept}")
    set_tests_properties(fuzz_${target}_regressions PROPERTIES LABELS fuzz)
  endif()
endforeach()
target_sources(fuzz_ranges PRIVATE ${PROJECT_SOURCE_DIR}/apps/wheelset/ranges.cpp)
target_include_directories(fuzz_ranges PRIVATE ${PROJECT_SOURCE_DIR}/apps/wheelset)
