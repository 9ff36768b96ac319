# guidedog: the one firmware binary; its tools are subcommands. Board tools come with the linked board.
# gd_firmware: the firmware's object graph and loop (dog.cpp) with the vision side, shared by the binary and
# the tests that run the whole firmware (allocation counting); gd_firmware_sim: the simulator's tools.
add_library(gd_firmware STATIC dog.cpp console_link.cpp perception.cpp drive_plan.cpp base_check.cpp)
target_include_directories(gd_firmware PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gd_firmware PUBLIC gd_hal_iface gd_pioneer gd_serial gd_vision gd_mission yaml-cpp nlohmann_json::nlohmann_json ${OpenCV_LIBS} PRIVATE gd_warnings)
target_include_directories(gd_firmware SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

# Subcommands every build has: the firmware itself, calibration, and the commissioning tools for the real
# devices (base-check, camera-check, buttons-check, check-config), which open the devices they are given.
add_library(gd_commands STATIC cmd_run.cpp cmd_pano_calibrate.cpp cmd_calibrate.cpp cmd_device.cpp)
target_include_directories(gd_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gd_commands PUBLIC gd_firmware gd_linux CLI11::CLI11 PRIVATE gd_warnings)

add_library(gd_firmware_sim STATIC sim_tools.cpp eval_perception.cpp sim_mission.cpp eval_summary.cpp box_passage.cpp)
target_include_directories(gd_firmware_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gd_firmware_sim PUBLIC gd_firmware gd_sim CLI11::CLI11 PRIVATE gd_warnings)

# One firmware, two boards chosen at link time. `guidedog` gets GUIDEDOG_BOARD; with the sim board the
# linux board's build is made as well (firmware/linux/guidedog), for the test against real drivers.
function(guidedog_executable target board)
  if(board STREQUAL "sim")
    add_executable(${target} main.cpp)
  else()
    add_executable(${target} main.cpp device_tools.cpp)
  endif()
  target_compile_definitions(${target} PRIVATE GUIDEDOG_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GUIDEDOG_BOARD_NAME="${board}")
  target_link_libraries(${target} PRIVATE gd_commands gd_board_${board} gd_warnings)
  if(board STREQUAL "sim")
    target_link_libraries(${target} PRIVATE gd_firmware_sim)
  endif()
  set_target_properties(${target} PROPERTIES OUTPUT_NAME guidedog)
endfunction()
guidedog_executable(guidedog ${GUIDEDOG_BOARD})
if(GUIDEDOG_BOARD STREQUAL "sim")
  guidedog_executable(guidedog_linux_board linux)
  set_target_properties(guidedog_linux_board PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/linux)
endif()
install(TARGETS guidedog RUNTIME DESTINATION bin)
