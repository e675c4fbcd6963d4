#include "machine_context.h"

#include <benchmark/benchmark.h>

#include <fstream>
#include <map>
#include <string>

#include "glint/isa.h"

namespace glint::bench {
namespace {

// The first processor's "model name" of /proc/cpuinfo, with its family and model numbers:
// a VM may report one name ("AMD EPYC") for hosts of different generations.
std::string cpu_model() {
    std::ifstream cpuinfo("/proc/cpuinfo");
    std::map<std::string, std::string> fields;
    for (std::string line; std::getline(cpuinfo, line) && !line.empty();) {
        const std::size_t colon = line.find(':');
        if (colon == std::string::npos || colon == 0) continue;
        const std::size_t key_end = line.find_last_not_of(" \t", colon - 1);
        const std::size_t value = line.find_first_not_of(" \t", colon + 1);
        fields[line.substr(0, key_end + 1)] = value == std::string::npos ? "" : line.substr(value);
    }
    if (!fields.contains("model name")) return "unknown";
    return fields["model name"] + " (family " + fields["cpu family"] + ", model " +
           fields["model"] + ")";
}

}  // namespace

void add_machine_context() {
    benchmark::AddCustomContext("cpu_model", cpu_model());
    benchmark::AddCustomContext("glint_isa", std::string(to_string(resolve_isa(Isa::automatic))));
    std::string supported;
    for (const Isa isa : {Isa::scalar, Isa::sse4, Isa::avx2, Isa::avx512}) {
        if (!isa_supported(isa)) continue;
        if (!supported.empty()) supported += ' ';
        supported += to_string(isa);
    }
    benchmark::AddCustomContext("glint_isas_supported", supported);
}

}  // namespace glint::bench
