# The physics library. Each area adds its sources with target_sources() in its own CMakeLists.txt,
# so that areas can grow independently; lower areas never include higher ones (scripts/check_layers.py, a test, says the order).
add_library(wheelset_lib)
add_library(wheelset::wheelset ALIAS wheelset_lib)
set_target_properties(wheelset_lib PROPERTIES OUTPUT_NAME wheelset)
set_target_properties(wheelset_lib PROPERTIES EXPORT_NAME wheelset)
target_include_directories(wheelset_lib PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
                                               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(wheelset_lib PUBLIC cxx_std_20)
target_link_libraries(wheelset_lib
  PUBLIC Eigen3::Eigen fmt::fmt tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
  PRIVATE SUNDIALS::arkode_shared SUNDIALS::kinsol_shared SUNDIALS::nvecserial_shared SUNDIALS::sunlinsoldense_shared SUNDIALS::sunmatrixdense_shared
  PRIVATE $<BUILD_INTERFACE:wheelset_warnings>)
target_compile_definitions(wheelset_lib PUBLIC WHEELSET_VERSION="${PROJECT_VERSION}"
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
