// The OpenHaptics HD API emulator: the C entry points of HD/hd.h and the test side of
// hd_emulator.h. One process-global device, as with the real library. A scheduler tick allocates
// nothing (fixed tables, a reserved force record), so a test can count the allocations of the
// backend's servo callback.
#include "hd_emulator.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <thread>

namespace teleop::testing::hd_emulator {
namespace {

using SteadyClock = std::chrono::steady_clock;

constexpr HHD kHandle = 1;
constexpr std::size_t kMaxForcesRecorded = 100000;
constexpr std::size_t kMaxCallbacks = 16;
constexpr std::size_t kMaxSyncCalls = 8;
constexpr std::size_t kMaxPendingErrors = 16;

struct Entry {
  HDSchedulerCallback callback{nullptr};
  void* data{nullptr};
  HDushort priority{0};
  HDSchedulerHandle handle{0};  // 0 for a synchronous call
  bool* done{nullptr};          // a synchronous call's completion flag
};

struct Emulator {
  std::mutex mutex;  // guards everything but the thread and tick_mutex
  std::condition_variable changed;
  std::mutex tick_mutex;  // held by the scheduler thread for a whole tick

  DeviceScript script;
  Pose pose;
  HDenum calibration{HD_CALIBRATION_OK};
  int fail_frames{0};
  HDerror fail_code{HD_SUCCESS};
  Record record;

  std::array<Entry, kMaxCallbacks> async{};  // by falling priority
  std::size_t async_count{0};
  std::array<Entry, kMaxSyncCalls> sync{};
  std::size_t sync_count{0};
  HDSchedulerHandle next_handle{1};

  bool paused{false};
  bool stopping{false};
  std::thread scheduler;
  std::thread::id scheduler_id;
};

Emulator& State() {
  static Emulator emulator;
  return emulator;
}

// the calling thread's error stack (HD keeps errors per thread)
struct ErrorStack {
  std::array<HDErrorInfo, kMaxPendingErrors> errors{};
  std::size_t head{0}, count{0};
};
thread_local ErrorStack t_errors;

// the frame open on the calling thread
struct Frame {
  bool open{false};
  Pose pose;
  std::array<double, 3> force_n{0, 0, 0};
};
thread_local Frame t_frame;

void PushError(HDerror code, int internal = 0, HHD device = kHandle) {
  if (t_errors.count == kMaxPendingErrors) return;
  t_errors.errors[(t_errors.head + t_errors.count) % kMaxPendingErrors] = {code, internal, device};
  ++t_errors.count;
}

// caller holds the mutex
void Violation(Emulator& e) {
  ++e.record.contract_violations;
  PushError(kContractViolation);
}

bool OnScheduler(const Emulator& e) { return std::this_thread::get_id() == e.scheduler_id; }

// one tick: every callback in priority order, synchronous ones once; while paused only the
// synchronous ones, and the tick does not count
void RunTick(Emulator& e) {
  std::array<Entry, kMaxCallbacks + kMaxSyncCalls> entries{};
  std::size_t n = 0;
  bool paused = false;
  {
    std::lock_guard<std::mutex> lock(e.mutex);
    paused = e.paused;
    if (!paused) {
      for (std::size_t i = 0; i < e.async_count; ++i) entries[n++] = e.async[i];
    }
    for (std::size_t i = 0; i < e.sync_count; ++i) entries[n++] = e.sync[i];
    e.sync_count = 0;
  }
  // by falling priority, stable (an insertion sort: std::stable_sort may allocate)
  for (std::size_t i = 1; i < n; ++i) {
    for (std::size_t j = i; j > 0 && entries[j - 1].priority < entries[j].priority; --j) {
      std::swap(entries[j - 1], entries[j]);
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const HDCallbackCode code = entries[i].callback(entries[i].data);
    std::lock_guard<std::mutex> lock(e.mutex);
    if (entries[i].done != nullptr) {
      *entries[i].done = true;
    } else if (code == HD_CALLBACK_DONE) {
      auto end = e.async.begin() + e.async_count;
      auto it = std::find_if(e.async.begin(), end,
                             [&](const Entry& a) { return a.handle == entries[i].handle; });
      if (it != end) {
        std::move(it + 1, end, it);
        --e.async_count;
      }
    }
  }
  std::lock_guard<std::mutex> lock(e.mutex);
  if (!paused) ++e.record.ticks;
}

void SchedulerLoop() {
  Emulator& e = State();
  SteadyClock::time_point next = SteadyClock::now();
  for (;;) {
    next += std::chrono::milliseconds(1);
    std::this_thread::sleep_until(next);
    // far behind (a loaded machine): carry on from now instead of bursting to catch up
    if (SteadyClock::now() - next > std::chrono::milliseconds(20)) next = SteadyClock::now();
    std::lock_guard<std::mutex> tick(e.tick_mutex);
    {
      std::lock_guard<std::mutex> lock(e.mutex);
      if (e.stopping) return;
    }
    RunTick(e);
    e.changed.notify_all();
  }
}

// caller holds the mutex
void Log(Emulator& e, const char* call) { e.record.calls.emplace_back(call); }

}  // namespace

void Reset(const DeviceScript& script) {
  Emulator& e = State();
  if (e.scheduler.joinable()) hdStopScheduler();
  std::lock_guard<std::mutex> lock(e.mutex);
  e.script = script;
  e.pose = Pose{};
  e.calibration = script.calibration;
  e.fail_frames = 0;
  e.fail_code = HD_SUCCESS;
  e.record = Record{};
  e.record.forces_n.reserve(kMaxForcesRecorded);
  e.async_count = 0;
  e.sync_count = 0;
  e.next_handle = 1;
  e.paused = false;
  e.stopping = false;
  t_errors = ErrorStack{};
  t_frame = Frame{};
}

void SetPose(const Pose& pose) {
  Emulator& e = State();
  std::lock_guard<std::mutex> lock(e.mutex);
  e.pose = pose;
}

void SetCalibration(HDenum status) {
  Emulator& e = State();
  std::lock_guard<std::mutex> lock(e.mutex);
  e.calibration = status;
}

void FailFrames(int count, HDerror code) {
  Emulator& e = State();
  std::lock_guard<std::mutex> lock(e.mutex);
  e.fail_frames = count;
  e.fail_code = code;
}

void PauseServo() {
  Emulator& e = State();
  std::lock_guard<std::mutex> tick(e.tick_mutex);
  std::lock_guard<std::mutex> lock(e.mutex);
  e.paused = true;
}

void ResumeServo() {
  Emulator& e = State();
  std::lock_guard<std::mutex> lock(e.mutex);
  e.paused = false;
}

bool WaitForTicks(long count) {
  Emulator& e = State();
  std::unique_lock<std::mutex> lock(e.mutex);
  const long target = e.record.ticks + count;
  return e.changed.wait_for(lock, std::chrono::seconds(2),
                            [&] { return e.record.ticks >= target; });
}

Record Snapshot() {
  Emulator& e = State();
  std::lock_guard<std::mutex> lock(e.mutex);
  return e.record;
}

}  // namespace teleop::testing::hd_emulator

// ---- the HD API -------------------------------------------------------------------------------

using teleop::testing::hd_emulator::Emulator;
using teleop::testing::hd_emulator::kContractViolation;
using teleop::testing::hd_emulator::kDeviceNotFound;
namespace emu = teleop::testing::hd_emulator;

extern "C" {

HHD hdInitDevice(HDstring pConfigName) {
  Emulator& e = emu::State();
  std::lock_guard<std::mutex> lock(e.mutex);
  ++e.record.init_calls;
  e.record.init_name = pConfigName == HD_DEFAULT_DEVICE ? "<default>" : pConfigName;
  emu::Log(e, "hdInitDevice");
  if (e.script.init_error != HD_SUCCESS) {
    emu::PushError(e.script.init_error, e.script.init_internal_error, HD_INVALID_HANDLE);
    return HD_INVALID_HANDLE;
  }
  if (pConfigName != HD_DEFAULT_DEVICE && e.script.name != pConfigName) {
    emu::PushError(kDeviceNotFound, 0, HD_INVALID_HANDLE);
    return HD_INVALID_HANDLE;
  }
  if (e.record.device_open) {
    emu::Violation(e);
    return HD_INVALID_HANDLE;
  }
  e.record.device_open = true;
  return emu::kHandle;
}

void hdDisableDevice(HHD hHD) {
  Emulator& e = emu::State();
  std::lock_guard<std::mutex> lock(e.mutex);
  emu::Log(e, "hdDisableDevice");
  if (hHD != emu::kHandle || !e.record.device_open) return emu::Violation(e);
  e.record.device_open = false;
  e.record.device_disabled = true;
  e.record.force_output_enabled = false;
}

void hdBeginFrame(HHD hHD) {
  Emulator& e = emu::State();
  std::lock_guard<std::mutex> lock(e.mutex);
  if (hHD != emu::kHandle || !e.record.device_open || !emu::OnScheduler(e) || emu::t_frame.open) {
    return emu::Violation(e);
  }
  emu::t_frame.open = true;
  emu::t_frame.pose = e.pose;
  emu::t_frame.force_n = {0, 0, 0};
}

void hdEndFrame(HHD hHD) {
  Emulator& e = emu::State();
  std::lock_guard<std::mutex> lock(e.mutex);
  if (hHD != emu::kHandle || !emu::t_frame.open) return emu::Violation(e);
  emu::t_frame.open = false;
  const std::array<double, 3> rendered =
      e.record.force_output_enabled ? emu::t_frame.force_n : std::array<double, 3>{0, 0, 0};
  e.record.last_force_n = rendered;
  if (e.record.forces_n.size() < emu::kMaxForcesRecorded) e.record.forces_n.push_back(rendered);
  ++e.record.frames;
  if (e.fail_frames > 0) {
    --e.fail_frames;
    emu::PushError(e.fail_code);
  }
}

void hdEnable(HDenum cap) {
  Emulator& e = emu::State();
  std::lock_guard<std::mutex> lock(e.mutex);
  emu::Log(e, "hdEnable");
  if (cap != HD_FORCE_OUTPUT || !e.record.device_open) return emu::Violation(e);
  e.record.force_output_enabled = true;
}

void hdGetDoublev(HDenum pname, HDdouble* params) {
  Emulator& e = emu::State();
  std::lock_guard<std::mutex> lock(e.mutex);
  const emu::Pose& pose = emu::t_frame.pose;
  const bool in_frame = emu::t_frame.open;
  switch (pname) {
    case HD_CURRENT_POSITION:
      if (!in_frame) return emu::Violation(e);
      std::memcpy(params, pose.p_mm.data(), sizeof(pose.p_mm));
      return;
    case HD_CURRENT_TRANSFORM:
      if (!in_frame) return emu::Violation(e);
      std::memcpy(params, pose.transform.data(), sizeof(pose.transform));
      return;
    case HD_CURRENT_JOINT_ANGLES:
      if (!in_frame) return emu::Violation(e);
      std::memcpy(params, pose.joint_rad.data(), sizeof(pose.joint_rad));
      return;
    default:
      break;
  }
  if (!e.record.device_open) return emu::Violation(e);
  switch (pname) {
    case HD_NOMINAL_MAX_FORCE:
      *params = e.script.max_force_n;
      return;
    case HD_NOMINAL_MAX_CONTINUOUS_FORCE:
      *params = e.script.max_continuous_force_n;
      return;
    case HD_NOMINAL_MAX_STIFFNESS:
      *params = e.script.max_stiffness_n_per_mm;
      return;
    case HD_USABLE_WORKSPACE_DIMENSIONS:
      std::memcpy(params, e.script.workspace_mm.data(), sizeof(e.script.workspace_mm));
      return;
    default:
      return emu::Violation(e);
  }
}

void hdGetIntegerv(HDenum pname, HDint* params) {
  Emulator& e = emu::State();
  std::lock_guard<std::mutex> lock(e.mutex);
  if (pname == HD_CURRENT_BUTTONS) {
    if (!emu::t_frame.open) return emu::Violation(e);
    *params = emu::t_frame.pose.buttons;
    return;
  }
  if (!e.record.device_open) return emu::Violation(e);
  switch (pname) {
    case HD_UPDATE_RATE:
      *params = e.script.update_rate_hz;
      return;
    case HD_CALIBRATION_STYLE:
      *params = e.script.calibration_styles;
      return;
    default:
      return emu::Violation(e);
  }
}

void hdSetDoublev(HDenum pname, const HDdouble* params) {
  Emulator& e = emu::State();
  std::lock_guard<std::mutex> lock(e.mutex);
  if (pname != HD_CURRENT_FORCE || !emu::t_frame.open) return emu::Violation(e);
  emu::t_frame.force_n = {params[0], params[1], params[2]};
}

HDErrorInfo hdGetError(void) {
  emu::ErrorStack& stack = emu::t_errors;
  if (stack.count == 0) return {HD_SUCCESS, 0, 0};
  const HDErrorInfo error = stack.errors[stack.head];
  stack.head = (stack.head + 1) % emu::kMaxPendingErrors;
  --stack.count;
  return error;
}

HDstring hdGetErrorString(HDerror errorCode) {
  Emulator& e = emu::State();
  std::lock_guard<std::mutex> lock(e.mutex);
  if (errorCode == HD_SUCCESS) return "no error";
  if (errorCode == e.script.init_error) return e.script.init_error_text.c_str();
  if (errorCode == kDeviceNotFound) return "no device of that name";
  if (errorCode == kContractViolation) return "call not allowed here";
  return "emulated device error";
}

HDenum hdCheckCalibration(void) {
  Emulator& e = emu::State();
  std::lock_guard<std::mutex> lock(e.mutex);
  emu::Log(e, "hdCheckCalibration");
  if (!e.record.device_open) {
    emu::Violation(e);
    return HD_CALIBRATION_NEEDS_MANUAL_INPUT;
  }
  return e.calibration;
}

void hdUpdateCalibration(HDenum style) {
  Emulator& e = emu::State();
  std::lock_guard<std::mutex> lock(e.mutex);
  emu::Log(e, "hdUpdateCalibration");
  if (!e.record.device_open) return emu::Violation(e);
  ++e.record.calibration_updates;
  e.record.last_calibration_style = style;
  // one style the device offers fixes a calibration that needs an update
  const bool offered = style != 0 && (style & (style - 1)) == 0 &&
                       (static_cast<int>(style) & e.script.calibration_styles) != 0;
  if (!offered) return emu::Violation(e);
  if (e.calibration == HD_CALIBRATION_NEEDS_UPDATE) e.calibration = HD_CALIBRATION_OK;
}

void hdStartScheduler(void) {
  Emulator& e = emu::State();
  std::lock_guard<std::mutex> lock(e.mutex);
  emu::Log(e, "hdStartScheduler");
  if (e.record.scheduler_running) return emu::Violation(e);
  e.stopping = false;
  e.record.scheduler_running = true;
  ++e.record.scheduler_starts;
  e.scheduler = std::thread(emu::SchedulerLoop);
  e.scheduler_id = e.scheduler.get_id();
}

void hdStopScheduler(void) {
  Emulator& e = emu::State();
  std::thread scheduler;
  {
    std::lock_guard<std::mutex> lock(e.mutex);
    emu::Log(e, "hdStopScheduler");
    if (!e.record.scheduler_running || emu::OnScheduler(e)) return emu::Violation(e);
    e.stopping = true;
    scheduler = std::move(e.scheduler);
  }
  scheduler.join();
  std::lock_guard<std::mutex> lock(e.mutex);
  e.record.scheduler_running = false;
  ++e.record.scheduler_stops;
  e.scheduler_id = std::thread::id();
}

HDSchedulerHandle hdScheduleAsynchronous(HDSchedulerCallback pCallback, void* pUserData,
                                         HDushort nPriority) {
  Emulator& e = emu::State();
  std::lock_guard<std::mutex> lock(e.mutex);
  emu::Log(e, "hdScheduleAsynchronous");
  if (pCallback == nullptr || e.async_count == emu::kMaxCallbacks) {
    emu::Violation(e);
    return 0;
  }
  const emu::Entry entry{pCallback, pUserData, nPriority, e.next_handle++, nullptr};
  auto end = e.async.begin() + e.async_count;
  auto at = std::find_if(e.async.begin(), end,
                         [&](const emu::Entry& a) { return a.priority < nPriority; });
  std::move_backward(at, end, end + 1);
  *at = entry;
  ++e.async_count;
  ++e.record.async_scheduled;
  e.record.last_async_priority = nPriority;
  return entry.handle;
}

void hdScheduleSynchronous(HDSchedulerCallback pCallback, void* pUserData, HDushort nPriority) {
  Emulator& e = emu::State();
  std::unique_lock<std::mutex> lock(e.mutex);
  emu::Log(e, "hdScheduleSynchronous");
  ++e.record.sync_calls;
  if (pCallback == nullptr || !e.record.scheduler_running || emu::OnScheduler(e) ||
      e.sync_count == emu::kMaxSyncCalls) {
    return emu::Violation(e);
  }
  bool done = false;
  e.sync[e.sync_count++] = {pCallback, pUserData, nPriority, 0, &done};
  if (!e.changed.wait_for(lock, std::chrono::seconds(5), [&] { return done; })) {
    emu::Violation(e);  // the servo loop is paused or hung
  }
}

void hdUnschedule(HDSchedulerHandle hHandle) {
  Emulator& e = emu::State();
  // between ticks, so a callback never runs after it was unscheduled
  bool on_scheduler = false;
  {
    std::lock_guard<std::mutex> lock(e.mutex);
    on_scheduler = emu::OnScheduler(e);
  }
  std::unique_lock<std::mutex> tick(e.tick_mutex, std::defer_lock);
  if (!on_scheduler) tick.lock();
  std::lock_guard<std::mutex> lock(e.mutex);
  emu::Log(e, "hdUnschedule");
  auto end = e.async.begin() + e.async_count;
  auto it =
      std::find_if(e.async.begin(), end, [&](const emu::Entry& a) { return a.handle == hHandle; });
  if (it == end) return emu::Violation(e);
  std::move(it + 1, end, it);
  --e.async_count;
  ++e.record.async_unscheduled;
}

}  // extern "C"
