// libFuzzer: a journal's begin record (the run's options, as `explore --resume` reads them from
// journal.jsonl's first line: station/src/run_options), on any bytes (corpus:
// tests/fuzz/corpus/journal_begin).
#include <cstdint>
#include <string>

#include "cli_support.hpp"
#include "run_options.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        nbv::station::run_options_from_begin_record(std::string(reinterpret_cast<const char*>(data), size), "journal.jsonl");
    } catch (const nbv::station::InputError&) {
    }
    return 0;
}
