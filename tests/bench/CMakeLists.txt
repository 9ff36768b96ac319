find_package(benchmark REQUIRED)
add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE gd_sim benchmark::benchmark gd_warnings)
