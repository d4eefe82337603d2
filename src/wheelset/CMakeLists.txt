# The physics library. Each area adds its sources with target_sources() in its own CMakeLists.txt,
# so that areas can grow independently; lower areas never include higher ones (scripts/check_layers.py, a test, says the order).
add_library(wheelset_lib)
add_library(wheelset::wheelset ALIAS wheelset_lib)
set_target_properties(wheelset_lib PROPERTIES OUTPUT_NAME wheelset)
set_target_properties(wheelset_lib PROPERTIES EXPORT_NAME wheelset)
target_include_directories(wheelset_lib PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
                                               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(wheelset_lib PUBLIC cxx_std_20)
# No C++ shared library beside libstdc++: fmt header-only, toml++'s implementation compiled once into the library
# (io/toml_impl.cpp, toml++'s TOML_HEADER_ONLY=0 mode) and SUNDIALS's static archives (position-independent, so the
# Python module links them too). Each shared library cost every start of the tool (bench/README.md, session 12).
target_link_libraries(wheelset_lib
  PUBLIC Eigen3::Eigen fmt::fmt-header-only nlohmann_json::nlohmann_json
  PRIVATE SUNDIALS::arkode_static SUNDIALS::kinsol_static SUNDIALS::nvecserial_static SUNDIALS::sunlinsoldense_static SUNDIALS::sunmatrixdense_static
  PRIVATE $<BUILD_INTERFACE:wheelset_warnings>)
target_include_directories(wheelset_lib SYSTEM PUBLIC $<TARGET_PROPERTY:tomlplusplus::tomlplusplus,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_definitions(wheelset_lib PUBLIC WHEELSET_VERSION="${PROJECT_VERSION}" TOML_HEADER_ONLY=0
  # the shipped profiles behind built-in names: the source tree's, else the installed copy (io/case_geometry.cpp)
  PRIVATE WHEELSET_SOURCE_DATA_DIR="${WHEELSET_DATA_DIR}" WHEELSET_INSTALLED_DATA_DIR="${WHEELSET_INSTALL_FULL_DATADIR}")

add_subdirectory(core)
add_subdirectory(contact)
add_subdirectory(io)
add_subdirectory(track)
add_subdirectory(solve)
add_subdirectory(dynamics)
add_subdirectory(analysis)
add_subdirectory(profile)
add_subdirectory(geometry)

install(TARGETS wheelset_lib EXPORT wheelsetTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/wheelset
        FILES_MATCHING PATTERN "*.hpp")
