add_executable(glint
    main.cpp
    camera_controller.cpp
    cli_common.cpp
    cmd_hash.cpp
    cmd_rays.cpp
    cmd_render.cpp
    cmd_trace.cpp
    cmd_view.cpp
    frame_flags.cpp
    frame_stats.cpp
    overlay.cpp
)
target_link_libraries(glint PRIVATE glint::core glint::render glint::flags CLI11::CLI11 glfw
                                    PkgConfig::IMGUI)
# GCC 12 warns falsely about std::string concatenation at -O2 (-Wrestrict, GCC PR 105329).
set_source_files_properties(frame_stats.cpp PROPERTIES COMPILE_OPTIONS -Wno-restrict)
