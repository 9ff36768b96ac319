# Mission: the path map, route files, the handle interface and (issue 5, in progress) the state machine; time is an argument.
add_library(gd_mission STATIC path_map.cpp route_file.cpp handle_ui.cpp state_machine.cpp localization.cpp guidance.cpp)
target_include_directories(gd_mission PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gd_mission PUBLIC gd_hal_iface PRIVATE gd_vision nlohmann_json::nlohmann_json gd_warnings)
