# Unit tests (labels "unit", "cli" and "slow", all three also run under the sanitizer preset) and validation tests
# against published results (label "validation"). Each area adds its sources to the executables from its own folder.
include(GoogleTest)

add_executable(wheelset_unit_tests)
target_link_libraries(wheelset_unit_tests PRIVATE wheelset::wheelset GTest::gtest_main GTest::gmock wheelset_warnings)
target_include_directories(wheelset_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(wheelset_unit_tests PRIVATE
  WHEELSET_DATA_DIR="${WHEELSET_DATA_DIR}"
  WHEELSET_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  WHEELSET_CLI="$<TARGET_FILE:wheelset_cli>")
add_dependencies(wheelset_unit_tests wheelset_cli)

add_subdirectory(core)
add_subdirectory(contact)
add_subdirectory(cli)
add_subdirectory(profile)
add_subdirectory(geometry)
add_subdirectory(track)
add_subdirectory(solve)
add_subdirectory(io)
add_subdirectory(dynamics)
add_subdirectory(analysis)

# The tests' contact-table cache (io/table_cache.hpp) lives in the build tree, not in the user's home.
set(test_env "WHEELSET_CACHE_DIR=${CMAKE_BINARY_DIR}/test-cache")

# Tiers by suite name: "cli" runs the wheelset executable (suites Cli*), "slow" takes over ~2 s (suites *Slow),
# "unit" is the rest. ctest -L unit is the quick loop; the sanitizer preset runs all three.
gtest_discover_tests(wheelset_unit_tests TEST_FILTER "Cli*:*/Cli*" TEST_LIST cli_tests
  PROPERTIES LABELS cli ENVIRONMENT "${test_env}" DISCOVERY_TIMEOUT 60)
gtest_discover_tests(wheelset_unit_tests TEST_FILTER "*Slow.*" TEST_LIST slow_tests
  PROPERTIES LABELS slow ENVIRONMENT "${test_env}" DISCOVERY_TIMEOUT 60)
gtest_discover_tests(wheelset_unit_tests TEST_FILTER "-Cli*:*/Cli*:*Slow.*" TEST_LIST unit_tests
  PROPERTIES LABELS unit ENVIRONMENT "${test_env}" DISCOVERY_TIMEOUT 60)

# Validation against published results (label "validation"); sources from tests/validation.
add_executable(wheelset_validation_tests)
target_link_libraries(wheelset_validation_tests PRIVATE wheelset::wheelset GTest::gtest_main wheelset_warnings)
target_include_directories(wheelset_validation_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(wheelset_validation_tests PRIVATE WHEELSET_DATA_DIR="${WHEELSET_DATA_DIR}")

add_subdirectory(validation)

gtest_discover_tests(wheelset_validation_tests
  PROPERTIES LABELS validation ENVIRONMENT "${test_env}" DISCOVERY_TIMEOUT 60)

# The main job at reduced length: every artefact exists and the report's numbers equal the JSON outputs (issue 6).
add_test(NAME study_quick_artefacts
  COMMAND env "WHEELSET_EXE=$<TARGET_FILE:wheelset_cli>" "PYTHONPATH=${PROJECT_SOURCE_DIR}/scripts:${PROJECT_BINARY_DIR}/python" /usr/bin/python3 -m pytest -q -p no:cacheprovider "${PROJECT_SOURCE_DIR}/scripts/wheelset_py")
set_tests_properties(study_quick_artefacts PROPERTIES LABELS study TIMEOUT 300 ENVIRONMENT "${test_env}")

# The Python module (label "python"): against the tool on the same cases, its errors and threads, the examples.
if(WHEELSET_BUILD_PYTHON)
  add_test(NAME python_module
    COMMAND env "WHEELSET_EXE=$<TARGET_FILE:wheelset_cli>" "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
            /usr/bin/python3 -m pytest -q -p no:cacheprovider "${PROJECT_SOURCE_DIR}/python/tests")
  set_tests_properties(python_module PROPERTIES LABELS python TIMEOUT 300 ENVIRONMENT "${test_env}")
endif()

# The installed package (label "package"): cmake --install into a fresh prefix, a downstream project built with
# find_package(wheelset) runs a case, the installed CLI and Python package work (tests/package/check.sh).
add_test(NAME package_downstream COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/package/check.sh" "${PROJECT_BINARY_DIR}")
set_tests_properties(package_downstream PROPERTIES LABELS package TIMEOUT 600)

# Malformed inputs as a new user tries them (label "cli", so also under the sanitizers): each refused with its exit
# code and a message naming the cause, none a crash, hang or partial result (scripts/probe_inputs.py, docs/hardening.md).
add_test(NAME malformed_inputs COMMAND /usr/bin/python3 "${PROJECT_SOURCE_DIR}/scripts/probe_inputs.py"
         --exe "$<TARGET_FILE:wheelset_cli>" --jobs 2)
set_tests_properties(malformed_inputs PROPERTIES LABELS cli TIMEOUT 600 ENVIRONMENT "${test_env}")

# The regression tier (label "regression"): the paper's cases and the examples against blessed outputs
# (tests/regression/blessed, re-blessed with scripts/regression.py bless; tolerances in that script).
add_test(NAME regression_blessed_outputs
  COMMAND /usr/bin/python3 "${PROJECT_SOURCE_DIR}/scripts/regression.py" check --exe "$<TARGET_FILE:wheelset_cli>")
set_tests_properties(regression_blessed_outputs PROPERTIES LABELS regression TIMEOUT 300 ENVIRONMENT "${test_env}")

# The layering check: a lower layer never includes a higher one (scripts/check_layers.py says the order).
add_test(NAME layering_check COMMAND /usr/bin/python3 "${PROJECT_SOURCE_DIR}/scripts/check_layers.py" "${PROJECT_SOURCE_DIR}")
set_tests_properties(layering_check PROPERTIES LABELS unit)
