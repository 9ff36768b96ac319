# Hardware abstraction: interfaces (include/hal), the Pioneer protocol, and the backends (linux, sim, mock).
add_library(gd_hal_iface INTERFACE)
target_include_directories(gd_hal_iface INTERFACE ${PROJECT_SOURCE_DIR}/hal/include ${PROJECT_SOURCE_DIR})

# ARCOS packet codec and the host-side base link: pure code over a SerialPort.
add_library(gd_pioneer STATIC pioneer/arcos_packet.cpp pioneer/sip.cpp pioneer/arcos_base_link.cpp)
target_link_libraries(gd_pioneer PUBLIC gd_hal_iface PRIVATE gd_warnings)

# termios serial port: shared by the real dog (UART) and the simulated one (pty).
add_library(gd_serial STATIC linux/serial_termios.cpp linux/service_notify.cpp)
target_link_libraries(gd_serial PUBLIC gd_hal_iface PRIVATE gd_warnings)

# The simulated guide dog.
add_library(gd_sim STATIC
  sim/scene_loader.cpp sim/world.cpp sim/omni_optics.cpp sim/renderer.cpp sim/pioneer_sim.cpp
  sim/pty_robot.cpp sim/sim_camera.cpp sim/sim_handle.cpp sim/sim_dog.cpp sim/map_report.cpp sim/scene_variant.cpp)
target_include_directories(gd_sim PUBLIC ${PROJECT_SOURCE_DIR}/hal/sim)
target_compile_definitions(gd_sim PRIVATE GUIDEDOG_SCENE_DIR="${PROJECT_SOURCE_DIR}/hal/sim/scenes")
target_link_libraries(gd_sim PUBLIC gd_hal_iface gd_pioneer gd_serial yaml-cpp ${OpenCV_LIBS} util PRIVATE gd_warnings)
target_include_directories(gd_sim SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

# Board selected at link time.
if(GUIDEDOG_BOARD STREQUAL "sim")
  add_library(gd_board STATIC sim/sim_board_factory.cpp)
  target_link_libraries(gd_board PUBLIC gd_sim PRIVATE gd_warnings)
else()
  message(FATAL_ERROR "GUIDEDOG_BOARD=${GUIDEDOG_BOARD}: only 'sim' exists so far (the linux board is issue 6)")
endif()
