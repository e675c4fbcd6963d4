add_executable(glint
    main.cpp
    cli_common.cpp
    cmd_hash.cpp
    cmd_rays.cpp
    cmd_trace.cpp
)
target_link_libraries(glint PRIVATE glint::core glint::flags CLI11::CLI11)
