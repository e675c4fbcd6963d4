# glint_render: the OpenGL 4.5 front end (G-buffer, readback, R-buffer, final pass) and the
# two places GL can run: a headless EGL context and a GLFW window.
set(GLINT_SHADERS
    ${CMAKE_CURRENT_SOURCE_DIR}/shaders/final.frag
    ${CMAKE_CURRENT_SOURCE_DIR}/shaders/gbuffer.frag
    ${CMAKE_CURRENT_SOURCE_DIR}/shaders/material.glsl
    ${CMAKE_CURRENT_SOURCE_DIR}/shaders/rbuffer.frag
    ${CMAKE_CURRENT_SOURCE_DIR}/shaders/rbuffer.vert
    ${CMAKE_CURRENT_SOURCE_DIR}/shaders/scene.vert
)
set(GLINT_EMBEDDED_SHADERS ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp)
add_custom_command(
    OUTPUT ${GLINT_EMBEDDED_SHADERS}
    COMMAND ${CMAKE_COMMAND} -DOUTPUT=${GLINT_EMBEDDED_SHADERS} "-DSOURCES=${GLINT_SHADERS}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_shaders.cmake
    DEPENDS ${GLINT_SHADERS} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_shaders.cmake
    COMMENT "Embedding GLSL shaders"
    VERBATIM)

add_library(glint_render
    src/color_target.cpp
    src/egl_context.cpp
    src/gbuffer.cpp
    src/gbuffer_readback.cpp
    src/gl_context.cpp
    src/gl_error.cpp
    src/glfw_window.cpp
    src/renderer.cpp
    src/scene_geometry.cpp
    src/shader_program.cpp
    ${GLINT_EMBEDDED_SHADERS}
)
add_library(glint::render ALIAS glint_render)
target_include_directories(glint_render PUBLIC include PRIVATE src)
target_link_libraries(glint_render
    PUBLIC glint::core OpenGL::OpenGL
    PRIVATE glint::flags OpenGL::EGL glfw TBB::tbb)
