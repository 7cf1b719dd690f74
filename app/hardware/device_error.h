#pragma once
/// The error every hardware backend throws when a device or port is missing, refuses to answer or
/// reports a fault it cannot recover from. `teleop` turns it into exit code 3; the message names
/// the device (port path, servo ID, UDP address) and what went wrong.

#include "app/teleop_error.h"

namespace teleop::app {

class DeviceError : public DeviceIoError {
 public:
  using DeviceIoError::DeviceIoError;
};

}  // namespace teleop::app
