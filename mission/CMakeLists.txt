# Mission: path map and route files, state machine, guidance, teaching tasks, the handle (issue 5); time is an argument.
add_library(gd_mission STATIC path_map.cpp route_file.cpp handle_ui.cpp state_machine.cpp localization.cpp guidance.cpp teach_tasks.cpp
            mission_log.cpp repeat.cpp teach.cpp)
target_include_directories(gd_mission PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gd_mission PUBLIC gd_hal_iface gd_vision PRIVATE nlohmann_json::nlohmann_json gd_warnings)
