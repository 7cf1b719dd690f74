#include "app/hardware/serial_port.h"

#include <fcntl.h>
#include <linux/serial.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "app/hardware/device_error.h"

namespace teleop::app {
namespace {

struct BaudSpeed {
  int baud;
  speed_t speed;
};

constexpr BaudSpeed kBauds[] = {
    {9600, B9600},       {19200, B19200},     {38400, B38400},     {57600, B57600},
    {115200, B115200},   {230400, B230400},   {460800, B460800},   {500000, B500000},
    {576000, B576000},   {921600, B921600},   {1000000, B1000000}, {2000000, B2000000},
    {3000000, B3000000}, {4000000, B4000000},
};

timespec ToTimespec(double seconds) {
  if (!(seconds > 0.0)) return {0, 0};
  const double whole = std::floor(seconds);
  timespec ts;
  ts.tv_sec = static_cast<time_t>(whole);
  ts.tv_nsec = static_cast<long>((seconds - whole) * 1e9);
  return ts;
}

// waits for `events` on fd for at most timeout_s; 1 ready, 0 timeout, −1 error
int Wait(int fd, short events, double timeout_s) {
  pollfd p{fd, events, 0};
  const timespec ts = ToTimespec(timeout_s);
  while (true) {
    const int r = ppoll(&p, 1, &ts, nullptr);
    if (r < 0 && errno == EINTR) continue;
    if (r > 0 && (p.revents & (POLLERR | POLLNVAL)) != 0) {
      errno = EIO;
      return -1;
    }
    return r;
  }
}

}  // namespace

bool SerialPort::IsSupportedBaud(int baud) {
  for (const BaudSpeed& b : kBauds) {
    if (b.baud == baud) return true;
  }
  return false;
}

const char* SerialPort::SupportedBauds() {
  return "9600, 19200, 38400, 57600, 115200, 230400, 460800, 500000, 576000, 921600, 1000000, "
         "2000000, 3000000, 4000000";
}

SerialPort::SerialPort(const std::string& path, int baud) : path_(path), baud_(baud) {
  speed_t speed = B0;
  for (const BaudSpeed& b : kBauds) {
    if (b.baud == baud) speed = b.speed;
  }
  if (speed == B0) {
    throw std::invalid_argument("serial port " + path + ": baud rate " + std::to_string(baud) +
                                " is not one of " + SupportedBauds());
  }
  fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    throw DeviceError("serial port " + path + ": cannot open (" + std::strerror(errno) + ")");
  }
  const auto fail = [&](const char* what) {
    const std::string reason = std::strerror(errno);
    ::close(fd_);
    fd_ = -1;
    throw DeviceError("serial port " + path + ": " + what + " (" + reason + ")");
  };
  if (!::isatty(fd_)) fail("not a serial device");
  termios tio{};
  if (::tcgetattr(fd_, &tio) != 0) fail("cannot read the terminal settings");
  // raw bytes both ways: no echo, no line editing, no CR/LF mapping, no signals
  ::cfmakeraw(&tio);
  tio.c_cflag &= ~(CSTOPB | PARENB | CRTSCTS | CSIZE);
  tio.c_cflag |= CS8 | CLOCAL | CREAD;
  tio.c_iflag &= ~(IXON | IXOFF | IXANY);
  // reads never block in the kernel: Read() waits with poll instead
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  if (::cfsetispeed(&tio, speed) != 0 || ::cfsetospeed(&tio, speed) != 0) {
    fail("cannot set the baud rate");
  }
  if (::tcsetattr(fd_, TCSANOW, &tio) != 0) fail("cannot apply raw 8N1 settings");
  // USB serial adapters: ask for the 1 ms latency timer; not every device has the flag
  serial_struct serial{};
  if (::ioctl(fd_, TIOCGSERIAL, &serial) == 0) {
    serial.flags |= ASYNC_LOW_LATENCY;
    ::ioctl(fd_, TIOCSSERIAL, &serial);
  }
  ::tcflush(fd_, TCIOFLUSH);
}

SerialPort::~SerialPort() {
  if (fd_ >= 0) ::close(fd_);
}

bool SerialPort::WriteAll(const std::uint8_t* bytes, std::size_t n, double timeout_s) noexcept {
  std::size_t written = 0;
  while (written < n) {
    const ssize_t k = ::write(fd_, bytes + written, n - written);
    if (k > 0) {
      written += static_cast<std::size_t>(k);
      continue;
    }
    if (k < 0 && errno == EINTR) continue;
    if (k < 0 && errno != EAGAIN && errno != EWOULDBLOCK) {
      errno_ = errno;
      return false;
    }
    // the output buffer is full: wait for room
    const int ready = Wait(fd_, POLLOUT, timeout_s);
    if (ready <= 0) {
      errno_ = ready == 0 ? ETIMEDOUT : errno;
      return false;
    }
  }
  return true;
}

long SerialPort::Read(std::uint8_t* out, std::size_t capacity, double timeout_s) noexcept {
  const int ready = Wait(fd_, POLLIN, timeout_s);
  if (ready < 0) {
    errno_ = errno;
    return -1;
  }
  if (ready == 0) return 0;
  while (true) {
    const ssize_t k = ::read(fd_, out, capacity);
    if (k >= 0) return static_cast<long>(k);
    if (errno == EINTR) continue;
    if (errno == EAGAIN || errno == EWOULDBLOCK) return 0;
    errno_ = errno;
    return -1;
  }
}

void SerialPort::FlushInput() noexcept { ::tcflush(fd_, TCIFLUSH); }

}  // namespace teleop::app
