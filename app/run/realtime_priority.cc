#include "app/run/realtime_priority.h"

#include <sched.h>

namespace teleop::app {

RealtimePriority::RealtimePriority(int priority) : thread_(pthread_self()) {
  if (pthread_getschedparam(thread_, &old_policy_, &old_param_) != 0) return;
  sched_param param{};
  param.sched_priority = priority;
  raised_ = pthread_setschedparam(thread_, SCHED_FIFO, &param) == 0;
}

RealtimePriority::~RealtimePriority() {
  if (raised_) pthread_setschedparam(thread_, old_policy_, &old_param_);
}

}  // namespace teleop::app
