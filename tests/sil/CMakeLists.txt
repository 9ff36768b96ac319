gd_test(sil_sim_run sil test_sim_run.cpp)
add_dependencies(sil_sim_run guidedog)
