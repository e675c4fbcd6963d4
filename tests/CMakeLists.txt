find_package(GTest REQUIRED)
include(GoogleTest)

add_library(glint_test_support STATIC test_support.cpp kernel_sets.cpp sixteen_lanes_avx2.cpp
    double_precision_check.cpp)
target_link_libraries(glint_test_support PUBLIC glint::core glint::flags GTest::gtest)
# The kernel sets (kernel_sets.h), and the tests of the SIMD kernels and the triangle bins,
# reach the tracer's private headers directly.
target_include_directories(glint_test_support PUBLIC ${PROJECT_SOURCE_DIR}/core/src)
target_compile_definitions(glint_test_support PRIVATE GLINT_EXE="$<TARGET_FILE:glint>")
add_dependencies(glint_test_support glint)

# Tests that need nothing but the build.
add_executable(glint_tests
    cli_test.cpp
    face_order_test.cpp
    flat_scene_test.cpp
    frame_cpu_test.cpp
    intersect_test.cpp
    key_stripes_test.cpp
    key_window_test.cpp
    simd_kernels_test.cpp
    model_loader_test.cpp
    parallel_determinism_test.cpp
    ray_file_test.cpp
    ray_io_kernel_test.cpp
    scenes_test.cpp
    tracer_oracle_test.cpp
    double_precision_test.cpp
    model_numbers_test.cpp
    triangle_bins_test.cpp
    triangle_grid_test.cpp
    side_split_test.cpp
    triangle_splitter_test.cpp
)
target_link_libraries(glint_tests PRIVATE glint_test_support glint::flags GTest::gtest_main)
gtest_discover_tests(glint_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# scripts/bench-tables, which prints docs/performance.md's tables, on a hand-made JSON.
add_test(NAME bench_tables COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_tables/check.sh)
set_tests_properties(bench_tables PROPERTIES LABELS scripts TIMEOUT 60)

# Tests that need the Stanford dragons: a fixture fetches them first (idempotent).
add_test(NAME fetch_models COMMAND ${PROJECT_SOURCE_DIR}/scripts/fetch-models)
set_tests_properties(fetch_models PROPERTIES FIXTURES_SETUP dragons TIMEOUT 600)
add_executable(glint_dragon_tests dragon_room_test.cpp golden_digest_test.cpp parallel_culling_test.cpp)
target_compile_definitions(glint_dragon_tests PRIVATE
    GLINT_GOLDEN_DIGESTS="${CMAKE_CURRENT_SOURCE_DIR}/golden/hit_digests.txt")
target_link_libraries(glint_dragon_tests PRIVATE glint_test_support glint::flags GTest::gtest_main)
gtest_discover_tests(glint_dragon_tests DISCOVERY_TIMEOUT 60
    PROPERTIES FIXTURES_REQUIRED dragons LABELS dragon TIMEOUT 1200)

# The GL frame under headless EGL (Mesa's llvmpipe where there is no GPU).
add_library(glint_gl_test_support STATIC gl_test_support.cpp)
target_link_libraries(glint_gl_test_support PUBLIC glint_test_support glint::render glint::flags)
target_compile_definitions(glint_gl_test_support PUBLIC
    GLINT_TEST_ARTIFACTS_DIR="${CMAKE_CURRENT_BINARY_DIR}/test-artifacts"
    GLINT_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")
add_executable(glint_render_tests app_render_test.cpp render_test.cpp)
target_link_libraries(glint_render_tests PRIVATE glint_gl_test_support glint::flags GTest::gtest_main)
# Mesa's llvmpipe keeps a few small blocks of its shader compiler until exit, which
# LeakSanitizer reports without a usable stack (112 bytes in 2 blocks here), so the GL tests
# run without leak detection; ASan's other checks stay on, and the CPU tests keep it.
set(glint_gl_test_env "")
if("address" IN_LIST GLINT_SANITIZE)
    set(glint_gl_test_env ENVIRONMENT ASAN_OPTIONS=detect_leaks=0)
endif()
gtest_discover_tests(glint_render_tests DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS gl TIMEOUT 600 ${glint_gl_test_env})
add_executable(glint_render_dragon_tests render_dragon_test.cpp)
target_link_libraries(glint_render_dragon_tests PRIVATE glint_gl_test_support glint::flags GTest::gtest_main)
gtest_discover_tests(glint_render_dragon_tests DISCOVERY_TIMEOUT 60
    PROPERTIES FIXTURES_REQUIRED dragons LABELS dragon TIMEOUT 600 ${glint_gl_test_env})

# GCC 12 warns falsely about std::string concatenation at -O2 (-Wrestrict, GCC PR 105329).
set_source_files_properties(model_loader_test.cpp PROPERTIES COMPILE_OPTIONS -Wno-restrict)
