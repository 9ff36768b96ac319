# Hardware abstraction: interfaces (include/hal), the Pioneer protocol, and the backends (linux, sim, mock).
add_library(gd_hal_iface INTERFACE)
target_include_directories(gd_hal_iface INTERFACE ${PROJECT_SOURCE_DIR}/hal/include ${PROJECT_SOURCE_DIR})

# ARCOS packet codec and the host-side base link: pure code over a SerialPort.
add_library(gd_pioneer STATIC pioneer/arcos_packet.cpp pioneer/sip.cpp pioneer/robot_info.cpp pioneer/arcos_base_link.cpp)
target_link_libraries(gd_pioneer PUBLIC gd_hal_iface PRIVATE gd_warnings)

# termios serial port: shared by the real dog (UART) and the simulated one (pty).
add_library(gd_serial STATIC linux/serial_termios.cpp linux/service_notify.cpp linux/journal_stream.cpp)
target_link_libraries(gd_serial PUBLIC gd_hal_iface PRIVATE gd_warnings)

# The simulated guide dog.
add_library(gd_sim STATIC
  sim/scene_loader.cpp sim/world.cpp sim/omni_optics.cpp sim/renderer.cpp sim/pioneer_sim.cpp
  sim/pty_robot.cpp sim/sim_camera.cpp sim/sim_handle.cpp sim/sim_dog.cpp sim/map_report.cpp sim/scene_variant.cpp)
target_include_directories(gd_sim PUBLIC ${PROJECT_SOURCE_DIR}/hal/sim)
target_compile_definitions(gd_sim PRIVATE GUIDEDOG_SCENE_DIR="${PROJECT_SOURCE_DIR}/hal/sim/scenes")
target_link_libraries(gd_sim PUBLIC gd_hal_iface gd_pioneer gd_serial yaml-cpp ${OpenCV_LIBS} util PRIVATE gd_warnings)
target_include_directories(gd_sim SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

# The real dog's devices: V4L2 camera, libgpiod 1.6 handle, the device configuration file.
pkg_check_modules(GPIOD REQUIRED IMPORTED_TARGET libgpiod>=1.6)
find_package(JPEG REQUIRED)
add_library(gd_linux STATIC linux/device_config.cpp linux/v4l2_camera.cpp linux/mjpeg_decoder.cpp linux/gpiod_handle.cpp linux/linux_board.cpp)
target_link_libraries(gd_linux PUBLIC gd_hal_iface gd_serial PkgConfig::GPIOD PRIVATE yaml-cpp JPEG::JPEG ${OpenCV_LIBS} gd_warnings)
target_include_directories(gd_linux SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# Boards (object libraries: Board::create is what gd_firmware asks of the link), one of which is linked
# into guidedog (GUIDEDOG_BOARD); the other exists for the tests (the VM
# test runs the linux board's build of the same firmware against real drivers).
add_library(gd_board_sim OBJECT sim/sim_board_factory.cpp)
target_link_libraries(gd_board_sim PUBLIC gd_sim PRIVATE gd_warnings)
add_library(gd_board_linux OBJECT linux/linux_board_factory.cpp)
target_link_libraries(gd_board_linux PUBLIC gd_linux PRIVATE gd_warnings)
if(NOT GUIDEDOG_BOARD STREQUAL "sim" AND NOT GUIDEDOG_BOARD STREQUAL "linux")
  message(FATAL_ERROR "GUIDEDOG_BOARD=${GUIDEDOG_BOARD}: sim or linux")
endif()
