#include <iostream>
#include <memory>
#include <string>

#include "commands.h"
#include "glint/ray_file.h"

namespace glint::app {

Command add_hash_command(CLI::App& app) {
    auto* cmd = app.add_subcommand("hash", "Print the SHA-256 digest of a .hits file's hits");
    auto file = std::make_shared<std::string>();
    cmd->add_option("file", *file, "a .hits file")->required();
    return {cmd, [file] {
                // Decoding first rejects anything that is not a well-formed .hits file.
                std::cout << hits_digest(read_hits(*file)) << '\n';
                return 0;
            }};
}

}  // namespace glint::app
