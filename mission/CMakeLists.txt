# Mission: the path map and the hierarchical state machine; time is an argument. Filled by issue 5.
add_library(gd_mission INTERFACE)
target_include_directories(gd_mission INTERFACE ${PROJECT_SOURCE_DIR})
