gd_test(sil_sim_run sil test_sim_run.cpp)
add_dependencies(sil_sim_run guidedog)
gd_test(sil_pano_calibrate sil test_pano_calibrate_cli.cpp)
add_dependencies(sil_pano_calibrate guidedog)
