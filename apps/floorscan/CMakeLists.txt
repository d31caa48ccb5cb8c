file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(floorscan ${app_sources})
# The app is the only place that joins the halves (e.g. the sensor check that runs the plan pipeline).
target_link_libraries(floorscan PRIVATE floorscan_plan floorscan_sim floorscan_eval floorscan_sensor
                      floorscan_io floorscan_cloud CLI11::CLI11)
floorscan_warnings(floorscan)
set_target_properties(floorscan PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
