# Vision: pure code over images and calibration tables (calibration, detectors). Filled by issues 3 and 4.
add_library(gd_vision INTERFACE)
target_include_directories(gd_vision INTERFACE ${PROJECT_SOURCE_DIR})
