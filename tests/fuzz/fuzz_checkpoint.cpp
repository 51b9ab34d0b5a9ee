// libFuzzer: the mission checkpoint of a session's resume.json (its "mission" object), as
// `explore --resume` reads it (station/src/checkpoint_json), on any bytes (corpus:
// tests/fuzz/corpus/checkpoint). Bytes that are no JSON are refused before it.
#include <cstdint>
#include <nlohmann/json.hpp>

#include "checkpoint_json.hpp"
#include "cli_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const nlohmann::json j = nlohmann::json::parse(data, data + size, nullptr, false);
    if (j.is_discarded()) return 0;
    try {
        nbv::station::checkpoint_from_json(j, "resume.json");
    } catch (const nbv::station::InputError&) {
    }
    return 0;
}
