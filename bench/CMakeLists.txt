find_package(benchmark REQUIRED)
# Embree 3 is only the benchmark's peer: without libembree-dev the bench builds without it.
find_package(embree 3 QUIET)

add_executable(glint_bench
    bench_main.cpp
    bench_scenes.cpp
    filter_case.cpp
    kernel_cases.cpp
    leaf_case.cpp
    line_transfer.cpp
    machine_ceiling.cpp
    machine_context.cpp
    paired_options.cpp
    triangle_passes.cpp
)
target_link_libraries(glint_bench PRIVATE glint::core glint::flags benchmark::benchmark)
# The filter, leaf and triangle-pass cases measure the tracer's private kernels directly.
target_include_directories(glint_bench PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
if(embree_FOUND)
    target_sources(glint_bench PRIVATE embree_cases.cpp embree_peer.cpp)
    target_link_libraries(glint_bench PRIVATE embree)
    target_compile_definitions(glint_bench PRIVATE GLINT_HAVE_EMBREE=1)
else()
    message(STATUS "Embree 3 not found: glint_bench is built without the Embree peer")
    target_compile_definitions(glint_bench PRIVATE GLINT_HAVE_EMBREE=0)
endif()

# glint_ab: two builds of the tracer, loaded as shared objects, frame by frame in one
# process (scripts/ab-builds makes the objects).
add_executable(glint_ab
    paired_builds.cpp
    tracer_build.cpp
    bench_scenes.cpp
    line_transfer.cpp
    machine_context.cpp
)
target_link_libraries(glint_ab PRIVATE glint::core glint::flags benchmark::benchmark
    ${CMAKE_DL_LIBS})
