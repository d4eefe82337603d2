cmake_minimum_required(VERSION 3.25)
project(wheelset VERSION 0.1.0 DESCRIPTION "Non-linear railway wheelset dynamics and derailment prediction" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(WHEELSET_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(WHEELSET_BUILD_BENCH "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(WHEELSET_WARNINGS_AS_ERRORS "Treat warnings as errors" OFF)
option(WHEELSET_BUILD_PYTHON "Build the Python module wheelset (pybind11)" ${PROJECT_IS_TOP_LEVEL})
option(WHEELSET_BUILD_FUZZ "Build the libFuzzer targets (clang, with -fsanitize=fuzzer-no-link on the whole build)" OFF)
include(GNUInstallDirs)

# All dependencies come from Debian packages (scripts/install-deps).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(wheelset_warnings INTERFACE)
# -Wno-restrict: GCC 12 reports false -Wrestrict positives inside libstdc++'s std::string at -O3 (GCC bug 105329).
target_compile_options(wheelset_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
                       $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict> $<$<BOOL:${WHEELSET_WARNINGS_AS_ERRORS}>:-Werror>)

# Where the shipped data (profiles, coefficient tables) lives, for the tests and the default search path; and where
# `cmake --install` puts it (share/wheelset/data).
set(WHEELSET_DATA_DIR "${PROJECT_SOURCE_DIR}/data")
set(WHEELSET_INSTALL_DATADIR "${CMAKE_INSTALL_DATADIR}/wheelset/data")
set(WHEELSET_INSTALL_FULL_DATADIR "${CMAKE_INSTALL_FULL_DATADIR}/wheelset/data")
# The Python module is a shared object that links the library: its code must be position-independent. Functions
# stay inlinable within their unit (-fno-semantic-interposition: nothing interposes a symbol of a static library).
if(WHEELSET_BUILD_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options($<$<CXX_COMPILER_ID:GNU>:-fno-semantic-interposition>)
endif()

add_subdirectory(src/wheelset)
add_subdirectory(apps/wheelset)
if(WHEELSET_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# The installed package: library, headers, CLI, data, case files and a CMake config (docs/install.md):
#   find_package(wheelset CONFIG REQUIRED)  +  target_link_libraries(app PRIVATE wheelset::wheelset)
include(CMakePackageConfigHelpers)
set(WHEELSET_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/wheelset")
install(EXPORT wheelsetTargets NAMESPACE wheelset:: DESTINATION ${WHEELSET_CMAKE_DIR})
configure_package_config_file(cmake/wheelsetConfig.cmake.in "${PROJECT_BINARY_DIR}/wheelsetConfig.cmake"
  INSTALL_DESTINATION ${WHEELSET_CMAKE_DIR} PATH_VARS WHEELSET_INSTALL_DATADIR)
write_basic_package_version_file("${PROJECT_BINARY_DIR}/wheelsetConfigVersion.cmake" COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/wheelsetConfig.cmake" "${PROJECT_BINARY_DIR}/wheelsetConfigVersion.cmake"
        DESTINATION ${WHEELSET_CMAKE_DIR})
install(DIRECTORY data/ DESTINATION ${WHEELSET_INSTALL_DATADIR})
install(DIRECTORY cases/ DESTINATION ${CMAKE_INSTALL_DATADIR}/wheelset/cases)

if(WHEELSET_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
if(WHEELSET_BUILD_FUZZ)
  if(NOT WHEELSET_BUILD_TESTS)
    message(FATAL_ERROR "WHEELSET_BUILD_FUZZ needs WHEELSET_BUILD_TESTS (the fuzz runs are tests)")
  endif()
  add_subdirectory(fuzz)
endif()
if(WHEELSET_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
