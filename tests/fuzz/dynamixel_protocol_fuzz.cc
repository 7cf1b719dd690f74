// libFuzzer driver for the Dynamixel Protocol 2.0 decoders (app/hardware/dynamixel_protocol.h):
// every input is searched for status and instruction packets, in one call and as a stream fed in
// pieces; the entry point aborts when an invariant breaks.
#include <cstddef>
#include <cstdint>

#include "app/hardware/dynamixel_protocol.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  teleop::app::FuzzDecodeStatus(data, size);
  return 0;
}
