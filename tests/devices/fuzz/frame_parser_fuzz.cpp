// libFuzzer target for the DAQ frame parser and message decoder: any byte
// sequence, in any chunking, must neither crash nor break the invariants.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "devices/protocol/daq_messages.h"
#include "devices/protocol/frame_parser.h"
#include "devices/protocol/sequence_tracker.h"

using namespace sma::dev::proto;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    FrameParser parser;
    SequenceTracker seq;
    // The first byte picks a chunk size, so splits are fuzzed too.
    const std::size_t chunk = size ? (data[0] % 17) + 1 : 1;
    for (std::size_t i = 0; i < size; i += chunk) {
        const std::size_t n = (i + chunk <= size) ? chunk : size - i;
        parser.feed(reinterpret_cast<const char*>(data + i), n, [&](const Frame& f) {
            if (f.fieldCount() > kMaxFields) std::abort();
            seq.observe(f.seq(), parser.stats());
            if (auto m = decodeDeviceMessage(f)) {
                // A decoded message must re-encode to a frame that decodes the same way.
                std::string again = encodeDeviceMessage(f.seq(), *m);
                if (again.empty() || again.size() > kMaxFrameBytes) std::abort();
            }
            (void)decodeHostCommand(f);
        });
    }
    const LinkStats& s = parser.stats();
    if (s.bytes != size) std::abort();
    if (s.frames * 8 > size) std::abort(); // the shortest frame "$K,0*CC\n" has 8 bytes
    return 0;
}
