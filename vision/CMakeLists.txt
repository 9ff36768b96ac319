# Vision: pure code over images and calibration tables (no HAL, no simulator types).
add_library(gd_vision STATIC perception_types.cpp ray_table.cpp color_kernels.cpp color_threshold_simd.cpp binary_ops.cpp edges.cpp line_hough.cpp env_window.cpp landmarks.cpp curb_detector.cpp obstacle_detector.cpp obstacle_standing.cpp obstacle_parallax.cpp obstacle_edges.cpp obstacle_triangulate.cpp exposure_control.cpp atomic_file.cpp ground_matching.cpp checkerboard.cpp ocam_pano.cpp calibration_file.cpp pano_tables.cpp ocam_model.cpp ocam_calibrate.cpp mirror_rings.cpp radial_model.cpp led_markers.cpp omni_geometry.cpp pano_calibration.cpp)
target_include_directories(gd_vision PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gd_vision PUBLIC Eigen3::Eigen PRIVATE gd_warnings)
target_link_libraries(gd_vision PRIVATE nlohmann_json::nlohmann_json)
target_link_libraries(gd_vision PUBLIC ${OpenCV_LIBS})
target_include_directories(gd_vision SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
