// libFuzzer driver for the UDP stylus wire format (app/hardware/udp_stylus_datagram.h): every
// input is tried as a stylus datagram and as a force datagram; one that decodes must encode back
// to the same bytes and values (the entry points abort otherwise).
#include <cstddef>
#include <cstdint>

#include "app/hardware/udp_stylus_datagram.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  teleop::app::FuzzDecodeStylusDatagram(data, size);
  teleop::app::FuzzDecodeForceDatagram(data, size);
  return 0;
}
