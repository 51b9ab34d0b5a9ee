// libFuzzer: the LMS2xx telegram reader and reply parsers on any bytes from a serial line
// (corpus: tests/fuzz/corpus/lms_telegram). The bytes arrive in two pieces, split at the first
// byte's value, as a port delivers them; every telegram found is parsed as each reply (0xB0 and 0xC4 measured values too).
// Nothing may throw: a bad telegram is dropped or its reply reports the error.
#include <algorithm>
#include <cstdint>

#include "nbv/drivers/lms/lms2xx_telegram.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace nbv::drivers::lms;
    if (size == 0) return 0;
    const std::size_t split = std::min<std::size_t>(data[0], size);
    TelegramReader reader;
    reader.feed({data, split});
    reader.feed({data + split, size - split});
    while (auto r = reader.next()) {
        if (r->kind != Received::Kind::Telegram) continue;
        const MeasuredValues m = parse_measured_values(r->telegram);
        for (std::size_t i = 0; i < m.ranges.size(); ++i) (void)m.range_m(i), (void)m.remission(i);
        (void)parse_mode_reply(r->telegram);
        (void)parse_variant_reply(r->telegram);
        (void)encode(r->telegram);  // a telegram read is one that can be written
    }
    return 0;
}
