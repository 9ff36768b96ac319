# guidedog: the one firmware binary; its tools are subcommands. Board tools come with the linked board.
# gd_firmware: the firmware's object graph and loop (dog.cpp) with the vision side, shared by the binary and
# the tests that run the whole firmware (allocation counting); gd_firmware_sim: the simulator's tools.
add_library(gd_firmware STATIC dog.cpp perception.cpp drive_plan.cpp)
target_include_directories(gd_firmware PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gd_firmware PUBLIC gd_hal_iface gd_pioneer gd_serial gd_vision gd_mission yaml-cpp nlohmann_json::nlohmann_json ${OpenCV_LIBS} PRIVATE gd_warnings)
target_include_directories(gd_firmware SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

add_executable(guidedog main.cpp cmd_run.cpp cmd_pano_calibrate.cpp cmd_calibrate.cpp)
target_compile_definitions(guidedog PRIVATE GUIDEDOG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(guidedog PRIVATE gd_firmware gd_board CLI11::CLI11 gd_warnings)
if(GUIDEDOG_BOARD STREQUAL "sim")
  add_library(gd_firmware_sim STATIC sim_tools.cpp eval_perception.cpp sim_mission.cpp)
  target_include_directories(gd_firmware_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(gd_firmware_sim PUBLIC gd_firmware gd_sim CLI11::CLI11 PRIVATE gd_warnings)
  target_link_libraries(guidedog PRIVATE gd_firmware_sim)
endif()
install(TARGETS guidedog RUNTIME DESTINATION bin)
