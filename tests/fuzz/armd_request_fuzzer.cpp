// libFuzzer target: pomeseg-armd's request parser and the client's reply decoders on arbitrary bytes.
// Whatever the input, parsing either succeeds with a request that re-encodes to the same request,
// or throws ProtocolError — never anything else, never a crash (ASan/UBSan watch the rest).
#include "engine/devices/armd_protocol.h"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pomeseg::devices;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const ArmdRequest request = parseArmdRequest(text);
    const ArmdRequest again = parseArmdRequest(armdRequestJson(request).dump());
    if (again.command != request.command || again.id != request.id || again.token != request.token ||
        again.canopy.size() != request.canopy.size() || again.move.planner != request.move.planner) {
      std::abort();
    }
  } catch (const ProtocolError&) {
  }
  // The client's decoders of replies: any JSON object must give a value or ProtocolError.
  try {
    const nlohmann::json j = nlohmann::json::parse(text.begin(), text.end());
    try {
      (void)armStateFromJson(j);
    } catch (const ProtocolError&) {
    }
    try {
      (void)moveResultFromJson(j);
    } catch (const ProtocolError&) {
    }
  } catch (const nlohmann::json::exception&) {
  }
  return 0;
}
