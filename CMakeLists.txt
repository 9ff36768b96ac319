# guidedog: firmware of the machine guide dog (Pioneer 3 base, two-mirror omni-camera).
cmake_minimum_required(VERSION 3.25)
project(guidedog VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(GUIDEDOG_WERROR "Treat warnings as errors in the project's own code" OFF)
option(GUIDEDOG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GUIDEDOG_TSAN "Build with ThreadSanitizer" OFF)
option(GUIDEDOG_TESTS "Build the tests" ON)
option(GUIDEDOG_BENCH "Build the benchmarks" ON)
# The HAL backend is chosen at link time: sim (the default, the simulated guide dog) or linux (the real dog).
set(GUIDEDOG_BOARD "sim" CACHE STRING "HAL board backend linked into guidedog: sim or linux")

# Warnings for the project's own targets only (third-party headers are SYSTEM includes).
add_library(gd_warnings INTERFACE)
target_compile_options(gd_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wfloat-conversion
  -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Wnull-dereference
  $<$<BOOL:${GUIDEDOG_WERROR}>:-Werror>)

if(GUIDEDOG_SANITIZE)
  # float-cast-overflow is not part of GCC's 'undefined': a double out of the target's range cast to an
  # integer is undefined behaviour all the same (a state file's 1e300 read as an int).
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer -fno-sanitize-recover=undefined,float-cast-overflow)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()
if(GUIDEDOG_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

find_package(PkgConfig REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
find_package(yaml-cpp REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json REQUIRED)

add_subdirectory(hal)
add_subdirectory(vision)
add_subdirectory(mission)
add_subdirectory(firmware)

if(GUIDEDOG_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
