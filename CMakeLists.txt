cmake_minimum_required(VERSION 3.25)
project(glint VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GLINT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GLINT_BUILD_BENCH "Build the Google Benchmark programs" ON)
set(GLINT_SANITIZE "" CACHE STRING "Sanitizers: empty, 'address;undefined' or 'thread'")

# Warnings and the flags every Glint target shares, as one INTERFACE target.
add_library(glint_flags INTERFACE)
add_library(glint::flags ALIAS glint_flags)
target_compile_options(glint_flags INTERFACE
    -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
    # GCC fuses a*b+c into FMA by default; the tracer's answers must not depend on that.
    -ffp-contract=off)
if(GLINT_SANITIZE)
    list(JOIN GLINT_SANITIZE "," glint_sanitizers)
    target_compile_options(glint_flags INTERFACE
        -fsanitize=${glint_sanitizers} -fno-sanitize-recover=all -fno-omit-frame-pointer)
    target_link_options(glint_flags INTERFACE -fsanitize=${glint_sanitizers})
endif()

find_package(TBB REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(assimp 5.2 REQUIRED)  # Debian's 5.2.5 reports itself as 5.2.4
find_package(OpenSSL REQUIRED)     # SHA-256 for hit digests
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)  # PNG files (Debian's libstb-dev)
# glvnd: libOpenGL for GL itself, libEGL for headless contexts (no GLX loader needed).
set(OpenGL_GL_PREFERENCE GLVND)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(glfw3 3.3 REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)  # the viewer's overlay (libimgui-dev)

add_subdirectory(core)
add_subdirectory(render)
add_subdirectory(app)

if(GLINT_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
if(GLINT_BUILD_BENCH)
    add_subdirectory(bench)
endif()
