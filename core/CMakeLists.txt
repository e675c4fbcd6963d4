# glint_core: scenes, files and the tracers. No OpenGL here, so it builds, tests and
# benchmarks on any machine.
add_library(glint_core
    src/animation.cpp
    src/ascii_ply.cpp
    src/builtin_scenes.cpp
    src/camera_matrices.cpp
    src/camera_rays.cpp
    src/dacrt_parallel.cpp
    src/dacrt_reference.cpp
    src/draw_ray.cpp
    src/face_order.cpp
    src/flat_scene.cpp
    src/half.cpp
    src/image.cpp
    src/isa.cpp
    src/model_loader.cpp
    src/model_stream.cpp
    src/oracle.cpp
    src/reference_renderer.cpp
    src/reflection_rays.cpp
    src/ray_file.cpp
    src/scene.cpp
    src/shading.cpp
    src/text_numbers.cpp
    src/simd/kernels.cpp
    src/simd/kernels_avx2.cpp
    src/simd/kernels_avx512.cpp
    src/simd/kernels_scalar.cpp
    src/simd/kernels_sse4.cpp
    src/simd/triangle_kernels_avx2.cpp
    src/simd/triangle_kernels_avx512.cpp
    src/triangle_grid.cpp
)
add_library(glint::core ALIAS glint_core)
target_include_directories(glint_core PUBLIC include PRIVATE src)
target_compile_definitions(glint_core PRIVATE
    GLINT_SOURCE_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
target_link_libraries(glint_core
    PUBLIC Eigen3::Eigen TBB::tbb
    PRIVATE glint::flags assimp::assimp OpenSSL::Crypto PkgConfig::STB)
