find_package(benchmark REQUIRED)

add_executable(glint_bench
    bench_main.cpp
    bench_scenes.cpp
)
target_link_libraries(glint_bench PRIVATE glint::core glint::flags benchmark::benchmark)
