#include "tests/support/dynamixel_emulator.h"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace teleop::testing {
namespace {

using app::DxlInstruction;
using app::GetLittleEndian;
using app::PutLittleEndian;

constexpr std::uint8_t kAccessError = 0x07;
constexpr std::uint8_t kDataLimitError = 0x06;
constexpr std::uint8_t kDataLengthError = 0x05;
constexpr std::uint8_t kInstructionError = 0x02;

// Interbotix's vx300s.yaml and servos_vx300s.csv: ID, model number, Drive Mode (yaml), Secondary
// ID, position limits [tick]
struct ServoRow {
  std::uint8_t id;
  std::uint16_t model;
  std::uint8_t drive_mode;
  std::uint8_t secondary_id;
  std::uint32_t min_tick, max_tick;
  int joint;  // arm joint, −1 gripper
};
constexpr ServoRow kRows[DynamixelEmulator::kServos] = {
    {1, 1120, 0, 255, 0, 4095, 0},   {2, 1120, 1, 255, 841, 2867, 1},
    {3, 1120, 0, 2, 841, 2867, 1},   {4, 1120, 1, 255, 898, 3094, 2},
    {5, 1120, 0, 4, 898, 3094, 2},   {6, 1120, 0, 255, 0, 4095, 3},
    {7, 1120, 1, 255, 830, 3504, 4}, {8, 1020, 0, 255, 0, 4095, 5},
    {9, 1020, 0, 255, 0, 4095, -1},
};

// the ID of the emulator's own barrier packets (Settle)
constexpr std::uint8_t kBarrierId = 252;

constexpr double kTicksPerRad = 4096.0 / (2.0 * M_PI);
// 0.229 rpm per velocity unit, in ticks per second
constexpr double kTicksPerSPerVelocityUnit = 0.229 / 60.0 * 4096.0;

bool ReadOnly(std::size_t address) {
  return address < 7 || address == app::kDxlHardwareErrorStatus.address ||
         address >= app::kDxlRealtimeTick.address;
}

void Put(std::array<std::uint8_t, app::kDxlTableSize>* table, const app::DxlItem& item,
         std::uint32_t value) {
  PutLittleEndian(value, item.size, table->data() + item.address);
}

std::uint32_t Get(const std::array<std::uint8_t, app::kDxlTableSize>& table,
                  const app::DxlItem& item) {
  return GetLittleEndian(table.data() + item.address, item.size);
}

bool Reverse(const std::array<std::uint8_t, app::kDxlTableSize>& table) {
  return (table[app::kDxlDriveMode.address] & app::kDxlDriveReverse) != 0;
}

bool TorqueOn(const std::array<std::uint8_t, app::kDxlTableSize>& table) {
  return table[app::kDxlTorqueEnable.address] != 0;
}

// a reported position (the register's convention) ↔ the horn's
double ToHorn(bool reverse, double reported) { return reverse ? 4096.0 - reported : reported; }

std::int64_t SteadyNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

DynamixelEmulator::DynamixelEmulator(const DynamixelEmulatorOptions& options)
    : options_(options), start_ns_(SteadyNs()) {
  for (int k = 0; k < kServos; ++k) {
    const ServoRow& row = kRows[k];
    Servo& s = servos_[k];
    s.start_id = row.id;
    auto& t = s.table;
    Put(&t, app::kDxlModelNumber, row.model);
    Put(&t, app::kDxlFirmwareVersion, options.firmware_version);
    Put(&t, app::kDxlId, row.id);
    Put(&t, app::kDxlBaudRate, 3);  // 1 Mbps
    Put(&t, app::kDxlReturnDelayTime, 0);
    Put(&t, app::kDxlDriveMode, row.drive_mode);
    Put(&t, app::kDxlOperatingMode, app::kDxlOperatingPosition);
    Put(&t, app::kDxlSecondaryId, row.secondary_id);
    Put(&t, app::kDxlProtocolType, 2);
    Put(&t, app::kDxlCurrentLimit, row.model == 1120 ? 2047 : 1193);
    Put(&t, app::kDxlVelocityLimit, 131);
    Put(&t, app::kDxlMaxPositionLimit, row.max_tick);
    Put(&t, app::kDxlMinPositionLimit, row.min_tick);
    Put(&t, app::kDxlShutdown, 52);
    Put(&t, app::kDxlStatusReturnLevel, 2);
    Put(&t, {76, 2}, 1920);  // velocity I gain
    Put(&t, {78, 2}, 100);   // velocity P gain
    Put(&t, app::kDxlPositionPGain, 800);
    Put(&t, {144, 2}, 120);  // 12.0 V
    Put(&t, app::kDxlPresentTemperature, 30);
    // at rest where the joint is; the goal register says the same
    const double reported =
        row.joint >= 0 ? std::round(options.q_initial[row.joint] * kTicksPerRad + 2048.0) : 2048.0;
    s.q0 = s.goal = ToHorn(row.drive_mode & app::kDxlDriveReverse, reported);
    Put(&t, app::kDxlGoalPosition, static_cast<std::uint32_t>(std::lround(reported)));
    std::copy(t.begin() + app::kDxlRamStart, t.end(), s.ram_at_power_on.begin());
  }
  if (!(options.reply_fault_probability >= 0.0 && options.reply_fault_probability <= 1.0)) {
    throw std::invalid_argument("DynamixelEmulator: reply_fault_probability must be in [0, 1]");
  }
  noise_.seed(options.seed);

  master_fd_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  char name[128];
  if (master_fd_ < 0 || ::grantpt(master_fd_) != 0 || ::unlockpt(master_fd_) != 0 ||
      ::ptsname_r(master_fd_, name, sizeof(name)) != 0) {
    throw std::runtime_error(std::string("DynamixelEmulator: no pseudo-terminal: ") +
                             std::strerror(errno));
  }
  port_ = name;
  // the emulator keeps the slave open too, raw, so the master never sees a hang-up in between
  slave_fd_ = ::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC);
  termios tio{};
  if (slave_fd_ < 0 || ::tcgetattr(slave_fd_, &tio) != 0) {
    throw std::runtime_error("DynamixelEmulator: cannot open " + port_);
  }
  ::cfmakeraw(&tio);
  ::tcsetattr(slave_fd_, TCSANOW, &tio);
  if (::pipe2(wake_, O_CLOEXEC) != 0) throw std::runtime_error("DynamixelEmulator: no pipe");
  thread_ = std::thread([this] { Serve(); });
}

DynamixelEmulator::~DynamixelEmulator() {
  const char stop = 1;
  if (::write(wake_[1], &stop, 1) != 1) std::abort();
  thread_.join();
  for (int fd : {master_fd_, slave_fd_, wake_[0], wake_[1]}) {
    if (fd >= 0) ::close(fd);
  }
}

// ---- the serving thread ----

void DynamixelEmulator::Serve() {
  pollfd fds[2] = {{master_fd_, POLLIN, 0}, {wake_[0], POLLIN, 0}};
  while (true) {
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      return;
    }
    if (fds[1].revents != 0) return;
    if ((fds[0].revents & POLLIN) == 0) continue;
    const ssize_t n = ::read(master_fd_, read_buffer_.data(), read_buffer_.size());
    if (n <= 0) continue;
    std::size_t taken = 0;
    while (taken < static_cast<std::size_t>(n)) {
      taken += stream_.Append(read_buffer_.data() + taken, static_cast<std::size_t>(n) - taken);
      while (true) {
        const app::DxlDecodeStatus status = stream_.Next(&request_);
        if (status == app::DxlDecodeStatus::kNoHeader ||
            status == app::DxlDecodeStatus::kTruncated) {
          break;
        }
        // a servo ignores a packet it cannot read (bad CRC, ...): the sender times out
        if (status != app::DxlDecodeStatus::kOk) continue;
        std::lock_guard<std::mutex> lock(mutex_);
        Handle(request_);
      }
    }
  }
}

double DynamixelEmulator::Now() const {
  if (options_.manual_clock) return manual_time_s_;
  return 1e-9 * static_cast<double>(SteadyNs() - start_ns_);
}

DynamixelEmulator::Servo* DynamixelEmulator::Find(std::uint8_t id) {
  for (Servo& s : servos_) {
    if (!Silent(s) && s.table[app::kDxlId.address] == id) return &s;
  }
  return nullptr;
}

void DynamixelEmulator::Handle(const app::DxlPacket& p) {
  if (p.id == kBarrierId && p.instruction == static_cast<std::uint8_t>(DxlInstruction::kPing)) {
    ++barriers_served_;
    settled_.notify_all();
    return;
  }
  ++counts_[p.instruction];
  const bool broadcast = p.id == app::kDxlBroadcastId;
  const std::uint8_t* params = p.params.data();
  const std::size_t n = p.n_params;
  std::uint8_t error = 0;
  switch (static_cast<DxlInstruction>(p.instruction)) {
    case DxlInstruction::kPing: {
      for (Servo& s : servos_) {
        if (Silent(s) || (!broadcast && s.table[app::kDxlId.address] != p.id)) continue;
        if (!Injected(&s, &error)) {
          Reply(&s, error, nullptr, 0);
          continue;
        }
        std::uint8_t info[3];
        std::memcpy(info, s.table.data(), 2);
        info[2] = s.table[app::kDxlFirmwareVersion.address];
        Reply(&s, error, info, 3);
      }
      return;
    }
    case DxlInstruction::kRead: {
      Servo* s = broadcast ? nullptr : Find(p.id);
      if (s == nullptr) return;
      if (!Injected(s, &error)) return Reply(s, error, nullptr, 0);
      if (n != 4) return Reply(s, error | kDataLengthError, nullptr, 0);
      const std::uint32_t address = GetLittleEndian(params, 2);
      const std::uint32_t length = GetLittleEndian(params + 2, 2);
      if (length == 0 || address + length > app::kDxlTableSize) {
        return Reply(s, error | kAccessError, nullptr, 0);
      }
      Refresh(s);
      return Reply(s, error, s->table.data() + address, length);
    }
    case DxlInstruction::kWrite: {
      if (n < 3) {
        if (Servo* s = broadcast ? nullptr : Find(p.id)) Reply(s, kDataLengthError, nullptr, 0);
        return;
      }
      const std::uint16_t address = static_cast<std::uint16_t>(GetLittleEndian(params, 2));
      for (Servo& s : servos_) {
        if (Silent(s)) continue;
        const bool primary = broadcast || s.table[app::kDxlId.address] == p.id;
        const bool shadow = !primary && s.table[app::kDxlSecondaryId.address] == p.id;
        if (!primary && !shadow) continue;
        std::uint8_t injected = 0;
        const bool execute = Injected(&s, &injected);
        const std::uint8_t result =
            execute ? ApplyWrite(&s, address, params + 2, n - 2, shadow) : 0;
        if (primary && !broadcast) Reply(&s, injected | result, nullptr, 0);
      }
      return;
    }
    case DxlInstruction::kReboot: {
      Servo* s = broadcast ? nullptr : Find(p.id);
      if (s == nullptr) return;
      if (!Injected(s, &error)) return Reply(s, error, nullptr, 0);
      // the status goes out first, then the servo restarts: torque off, error cleared, RAM reset
      Reply(s, error & ~app::kDxlAlertBit, nullptr, 0);
      Restart(s, options_.reboot_silent_s);
      return;
    }
    case DxlInstruction::kSyncRead: {
      if (!broadcast || n < 4) return;
      if (absent_after_id_ > 0 && absent_after_sync_reads_-- <= 0) {
        At(absent_after_id_).absent = true;
        absent_after_id_ = 0;
      }
      const std::uint32_t address = GetLittleEndian(params, 2);
      const std::uint32_t length = GetLittleEndian(params + 2, 2);
      for (std::size_t k = 4; k < n; ++k) {
        Servo* s = Find(params[k]);
        if (s == nullptr) continue;
        if (!Injected(s, &error)) {
          Reply(s, error, nullptr, 0);
          continue;
        }
        if (length == 0 || address + length > app::kDxlTableSize) {
          Reply(s, error | kAccessError, nullptr, 0);
          continue;
        }
        Refresh(s);
        Reply(s, error, s->table.data() + address, length);
      }
      return;
    }
    case DxlInstruction::kSyncWrite: {
      if (!broadcast || n < 4) return;
      const std::uint16_t address = static_cast<std::uint16_t>(GetLittleEndian(params, 2));
      const std::size_t length = GetLittleEndian(params + 2, 2);
      if (length == 0) return;
      if (address <= app::kDxlGoalPosition.address &&
          address + length >= app::kDxlGoalPosition.address + 4u) {
        ++goal_sync_writes_;
      }
      for (std::size_t k = 4; k + 1 + length <= n; k += 1 + length) {
        for (Servo& s : servos_) {
          if (Silent(s)) continue;
          const bool primary = s.table[app::kDxlId.address] == params[k];
          const bool shadow = !primary && s.table[app::kDxlSecondaryId.address] == params[k];
          if (!primary && !shadow) continue;
          std::uint8_t injected = 0;
          if (Injected(&s, &injected)) ApplyWrite(&s, address, params + k + 1, length, shadow);
        }
      }
      return;
    }
    default: {
      Servo* s = broadcast ? nullptr : Find(p.id);
      if (s != nullptr) Reply(s, kInstructionError, nullptr, 0);
      return;
    }
  }
}

bool DynamixelEmulator::Injected(Servo* s, std::uint8_t* error) {
  *error = 0;
  if (s->table[app::kDxlHardwareErrorStatus.address] != 0) *error |= app::kDxlAlertBit;
  if (s->error_replies == 0) return true;
  *error |= s->error;
  if (s->error_replies > 0) --s->error_replies;
  return (s->error & 0x7F) == 0;
}

std::uint8_t DynamixelEmulator::ApplyWrite(Servo* s, std::uint16_t address,
                                           const std::uint8_t* data, std::size_t n,
                                           bool as_shadow) {
  if (n == 0) return kDataLengthError;
  if (address + n > app::kDxlTableSize) return kAccessError;
  const bool torque = TorqueOn(s->table);
  for (std::size_t a = address; a < address + n; ++a) {
    if (ReadOnly(a)) return kAccessError;
    if (a < app::kDxlRamStart && (torque || as_shadow)) return as_shadow ? 0 : kAccessError;
  }
  const std::size_t goal = app::kDxlGoalPosition.address;
  const bool writes_goal = address <= goal && address + n >= goal + 4;
  if (writes_goal) {
    const std::int32_t tick =
        static_cast<std::int32_t>(GetLittleEndian(data + (goal - address), 4));
    if (tick < static_cast<std::int32_t>(Get(s->table, app::kDxlMinPositionLimit)) ||
        tick > static_cast<std::int32_t>(Get(s->table, app::kDxlMaxPositionLimit))) {
      return kDataLimitError;
    }
  }
  const double now = Now();
  const bool torque_before = torque;
  std::memcpy(s->table.data() + address, data, n);
  const bool torque_after = TorqueOn(s->table);
  if (torque_before && !torque_after) Freeze(s, now);
  const bool reverse = Reverse(s->table);
  const double goal_horn =
      ToHorn(reverse, static_cast<std::int32_t>(Get(s->table, app::kDxlGoalPosition)));
  if (torque_after && (writes_goal || !torque_before)) Plan(s, now, goal_horn);
  return 0;
}

void DynamixelEmulator::Reply(Servo* s, std::uint8_t error, const std::uint8_t* params,
                              std::size_t n) {
  const std::uint8_t level = s->table[app::kDxlStatusReturnLevel.address];
  const std::uint8_t instruction = request_.instruction;
  const bool read = instruction == static_cast<std::uint8_t>(DxlInstruction::kRead) ||
                    instruction == static_cast<std::uint8_t>(DxlInstruction::kSyncRead);
  const bool ping = instruction == static_cast<std::uint8_t>(DxlInstruction::kPing);
  if (!ping && (level == 0 || (level == 1 && !read))) return;
  std::uint8_t id = s->table[app::kDxlId.address];
  if (misaddress_ > 0) {
    --misaddress_;
    id = static_cast<std::uint8_t>(id + 1);
  }
  if (shorten_ > 0 && n > 0) {
    --shorten_;
    --n;
  }
  if (!app::EncodeStatus(id, error, params, n, &reply_)) return;
  if (drop_ > 0) {
    --drop_;
    return;
  }
  if (corrupt_ > 0) {
    --corrupt_;
    reply_.data[reply_.size - 1] ^= 0x5A;
  }
  if (options_.reply_fault_probability > 0.0 && Draw() < options_.reply_fault_probability) {
    if (Draw() < 0.5) {
      ++lost_;
      return;
    }
    // one byte from the ID on (the header alone would just hide the packet) flipped
    ++corrupted_;
    const std::size_t at = 4 + static_cast<std::size_t>(noise_() % (reply_.size - 4));
    reply_.data[at] ^= static_cast<std::uint8_t>(1 + noise_() % 255);
  }
  ++replies_;
  std::size_t written = 0;
  while (written < reply_.size) {
    const ssize_t k = ::write(master_fd_, reply_.data.data() + written, reply_.size - written);
    if (k <= 0) return;
    written += static_cast<std::size_t>(k);
  }
}

bool DynamixelEmulator::Silent(const Servo& s) const {
  return s.absent || (s.silent_until_s >= 0.0 && Now() < s.silent_until_s);
}

void DynamixelEmulator::Restart(Servo* s, double silent_s) {
  const double now = Now();
  Freeze(s, now);
  std::copy(s->ram_at_power_on.begin(), s->ram_at_power_on.end(),
            s->table.begin() + app::kDxlRamStart);
  s->error_replies = 0;
  s->silent_until_s = now + silent_s;
  ++reboots_;
}

double DynamixelEmulator::Draw() {
  return static_cast<double>(noise_() >> 11) * (1.0 / 9007199254740992.0);  // 53 bits
}

// ---- motion ----

void DynamixelEmulator::Evaluate(const Servo& s, double t_s, double* q, double* v) const {
  const double tau = t_s - s.t0_s;
  const double T = s.t3_s, t1 = s.t1_s, vc = s.v_cruise;
  if (T <= 0.0 || tau >= T) {
    *q = s.goal;
    *v = 0.0;
  } else if (tau <= 0.0) {
    *q = s.q0;
    *v = s.v0;
  } else if (t1 <= 0.0) {
    *q = s.q0 + vc * tau;
    *v = vc;
  } else if (tau < t1) {
    *q = s.q0 + s.v0 * tau + (vc - s.v0) * tau * tau / (2.0 * t1);
    *v = s.v0 + (vc - s.v0) * tau / t1;
  } else if (tau < T - t1) {
    *q = s.q0 + (s.v0 + vc) * t1 / 2.0 + vc * (tau - t1);
    *v = vc;
  } else {
    const double r = tau - (T - t1);
    *q = s.q0 + (s.v0 + vc) * t1 / 2.0 + vc * (T - 2.0 * t1) + vc * r - vc * r * r / (2.0 * t1);
    *v = vc * (1.0 - r / t1);
  }
}

void DynamixelEmulator::Plan(Servo* s, double t_s, double goal) {
  double q = 0.0, v = 0.0;
  Evaluate(*s, t_s, &q, &v);
  if (!TorqueOn(s->table)) v = 0.0;
  s->t0_s = t_s;
  s->q0 = q;
  s->v0 = v;
  s->goal = goal;
  const double D = goal - q;
  const std::uint32_t velocity = Get(s->table, app::kDxlProfileVelocity);
  const std::uint32_t acceleration = Get(s->table, app::kDxlProfileAcceleration);
  if ((s->table[app::kDxlDriveMode.address] & app::kDxlDriveTimeBased) != 0) {
    s->t3_s = 1e-3 * velocity;
    s->t1_s = std::min(1e-3 * acceleration, 0.5 * s->t3_s);
    if (s->t3_s <= 0.0) {
      s->v_cruise = 0.0;
    } else if (s->t1_s <= 0.0) {
      s->v_cruise = D / s->t3_s;
    } else {
      s->v_cruise = (D - s->v0 * s->t1_s / 2.0) / (s->t3_s - s->t1_s);
    }
  } else {
    const double speed = velocity * kTicksPerSPerVelocityUnit;
    s->t1_s = 0.0;
    s->t3_s = speed > 0.0 ? std::abs(D) / speed : 0.0;
    s->v_cruise = s->t3_s > 0.0 ? D / s->t3_s : 0.0;
  }
}

void DynamixelEmulator::Freeze(Servo* s, double t_s) {
  double q = 0.0, v = 0.0;
  Evaluate(*s, t_s, &q, &v);
  s->t0_s = t_s;
  s->q0 = s->goal = q;
  s->v0 = s->v_cruise = s->t1_s = s->t3_s = 0.0;
}

void DynamixelEmulator::Refresh(Servo* s) const {
  const double now = Now();
  double q = 0.0, v = 0.0;
  Evaluate(*s, now, &q, &v);
  const bool reverse = Reverse(s->table);
  const double sign = reverse ? -1.0 : 1.0;
  auto& t = s->table;
  Put(&t, app::kDxlRealtimeTick, static_cast<std::uint32_t>(std::llround(now * 1e3)) % 32768u);
  Put(&t, app::kDxlMoving, now < s->t0_s + s->t3_s ? 1 : 0);
  Put(&t, app::kDxlPresentCurrent,
      static_cast<std::uint16_t>(static_cast<std::int16_t>(sign * s->current)));
  Put(&t, app::kDxlPresentVelocity,
      static_cast<std::uint32_t>(
          static_cast<std::int32_t>(std::lround(sign * v / kTicksPerSPerVelocityUnit))));
  Put(&t, app::kDxlPresentPosition,
      static_cast<std::uint32_t>(static_cast<std::int32_t>(std::lround(ToHorn(reverse, q)))));
}

// ---- the test's side ----

void DynamixelEmulator::Settle() const {
  app::DxlBytes barrier;
  app::EncodePing(kBarrierId, &barrier);
  std::unique_lock<std::mutex> lock(mutex_);
  const long target = ++barriers_sent_;
  // written on the emulator's own slave descriptor: it queues behind what the code under test
  // wrote before
  if (::write(slave_fd_, barrier.data.data(), barrier.size) != static_cast<ssize_t>(barrier.size)) {
    throw std::runtime_error("DynamixelEmulator: cannot write a barrier to " + port_);
  }
  if (!settled_.wait_for(lock, std::chrono::seconds(5),
                         [&] { return barriers_served_ >= target; })) {
    throw std::runtime_error("DynamixelEmulator: the serving thread did not catch up");
  }
}

const DynamixelEmulator::Servo& DynamixelEmulator::At(int id) const {
  if (id < 1 || id > kServos)
    throw std::out_of_range("DynamixelEmulator: no servo " + std::to_string(id));
  return servos_[id - 1];
}

DynamixelEmulator::Servo& DynamixelEmulator::At(int id) {
  if (id < 1 || id > kServos)
    throw std::out_of_range("DynamixelEmulator: no servo " + std::to_string(id));
  return servos_[id - 1];
}

void DynamixelEmulator::AdvanceTime(double dt_s) {
  Settle();
  std::lock_guard<std::mutex> lock(mutex_);
  manual_time_s_ += dt_s;
}

double DynamixelEmulator::now_s() const {
  Settle();
  std::lock_guard<std::mutex> lock(mutex_);
  return Now();
}

std::uint32_t DynamixelEmulator::Register(int id, const app::DxlItem& item) const {
  Settle();
  std::lock_guard<std::mutex> lock(mutex_);
  At(id);  // checks the ID
  Servo& s = servos_[id - 1];
  Refresh(&s);
  return Get(s.table, item);
}

void DynamixelEmulator::SetRegister(int id, const app::DxlItem& item, std::uint32_t value) {
  Settle();
  std::lock_guard<std::mutex> lock(mutex_);
  Put(&At(id).table, item, value);
}

std::int32_t DynamixelEmulator::PresentPosition(int id) const {
  return static_cast<std::int32_t>(Register(id, app::kDxlPresentPosition));
}

double DynamixelEmulator::PhysicalTicks(int id) const {
  Settle();
  std::lock_guard<std::mutex> lock(mutex_);
  double q = 0.0, v = 0.0;
  Evaluate(At(id), Now(), &q, &v);
  return q;
}

void DynamixelEmulator::SetPhysicalCurrent(int id, std::int16_t current) {
  Settle();
  std::lock_guard<std::mutex> lock(mutex_);
  At(id).current = current;
}

long DynamixelEmulator::Count(app::DxlInstruction instruction) const {
  Settle();
  std::lock_guard<std::mutex> lock(mutex_);
  return counts_[static_cast<std::uint8_t>(instruction)];
}

long DynamixelEmulator::goal_sync_writes() const {
  Settle();
  std::lock_guard<std::mutex> lock(mutex_);
  return goal_sync_writes_;
}

long DynamixelEmulator::replies() const {
  Settle();
  std::lock_guard<std::mutex> lock(mutex_);
  return replies_;
}

void DynamixelEmulator::CorruptNextReplies(int n) {
  Settle();
  std::lock_guard<std::mutex> lock(mutex_);
  corrupt_ = n;
}

void DynamixelEmulator::DropNextReplies(int n) {
  Settle();
  std::lock_guard<std::mutex> lock(mutex_);
  drop_ = n;
}

void DynamixelEmulator::MisaddressNextReplies(int n) {
  Settle();
  std::lock_guard<std::mutex> lock(mutex_);
  misaddress_ = n;
}

void DynamixelEmulator::ShortenNextReplies(int n) {
  Settle();
  std::lock_guard<std::mutex> lock(mutex_);
  shorten_ = n;
}

void DynamixelEmulator::MakeAbsentAfterSyncReads(int id, int n) {
  Settle();
  std::lock_guard<std::mutex> lock(mutex_);
  At(id);
  absent_after_id_ = id;
  absent_after_sync_reads_ = n;
}

void DynamixelEmulator::SetStatusError(int id, std::uint8_t error, int replies) {
  Settle();
  std::lock_guard<std::mutex> lock(mutex_);
  Servo& s = At(id);
  s.error = error;
  s.error_replies = replies;
}

void DynamixelEmulator::InjectHardwareError(int id, std::uint8_t hardware_error_status) {
  Settle();
  std::lock_guard<std::mutex> lock(mutex_);
  Servo& s = At(id);
  s.table[app::kDxlHardwareErrorStatus.address] = hardware_error_status;
  Freeze(&s, Now());
  s.table[app::kDxlTorqueEnable.address] = 0;
}

void DynamixelEmulator::SetAbsent(int id, bool absent) {
  Settle();
  std::lock_guard<std::mutex> lock(mutex_);
  At(id).absent = absent;
}

void DynamixelEmulator::RebootServo(int id, double silent_s) {
  Settle();
  std::lock_guard<std::mutex> lock(mutex_);
  Restart(&At(id), silent_s);
}

bool DynamixelEmulator::Rebooting(int id) const {
  Settle();
  std::lock_guard<std::mutex> lock(mutex_);
  const Servo& s = At(id);
  return s.silent_until_s >= 0.0 && Now() < s.silent_until_s;
}

long DynamixelEmulator::corrupted_replies() const {
  Settle();
  std::lock_guard<std::mutex> lock(mutex_);
  return corrupted_;
}

long DynamixelEmulator::lost_replies() const {
  Settle();
  std::lock_guard<std::mutex> lock(mutex_);
  return lost_;
}

long DynamixelEmulator::reboots() const {
  Settle();
  std::lock_guard<std::mutex> lock(mutex_);
  return reboots_;
}

}  // namespace teleop::testing
