#include "sim/mujoco_errors.h"

#include <csetjmp>
#include <cstdio>
#include <mutex>

namespace rsim::sim {
namespace {

thread_local std::jmp_buf* t_guard = nullptr;
thread_local std::string t_error;
thread_local std::vector<std::string> t_warnings;

std::string Text(const mjLogMessage* msg) {
  std::string text = msg->subject;
  if (msg->body != nullptr && *msg->body != '\0') text += std::string(": ") + msg->body;
  return text;
}

void Handler(const mjLogMessage* msg) {
  if (msg->level == mjLOG_ERROR) {
    t_error = Text(msg);
    if (t_guard != nullptr) std::longjmp(*t_guard, 1);
    // An error outside a guard is an rsim bug: say so loudly but keep the process alive (with
    // a handler installed MuJoCo returns from mju_error).
    std::fprintf(stderr, "rsim: unguarded MuJoCo error: %s\n", t_error.c_str());
    return;
  }
  if (msg->level == mjLOG_WARNING) t_warnings.push_back(Text(msg));
}

}  // namespace

void InstallMujocoLogHandler() {
  static std::once_flag once;
  std::call_once(once, [] {
    mjLogConfig config = mju_getLogConfig();
    config.logto_file = 0;     // never write MUJOCO_LOG.TXT into the user's folder
    config.logto_console = 0;  // rsim reports errors and warnings itself
    mju_setLogConfig(config);
    mju_setLogHandler(&Handler);
  });
}

namespace {

// Makes `buffer` the thread's innermost guard for its lifetime. It lives in CallGuarded's own
// frame, which a longjmp lands in, so its destructor runs on a normal return, after a MuJoCo
// error and when `fn` throws.
class GuardScope {
 public:
  explicit GuardScope(std::jmp_buf* buffer) : outer_(t_guard) { t_guard = buffer; }
  ~GuardScope() { t_guard = outer_; }
  GuardScope(const GuardScope&) = delete;
  GuardScope& operator=(const GuardScope&) = delete;

 private:
  std::jmp_buf* const outer_;
};

}  // namespace

bool CallGuarded(void (*fn)(void*), void* arg, std::string* error) {
  InstallMujocoLogHandler();
  std::jmp_buf buffer;
  const GuardScope scope(&buffer);
  if (setjmp(buffer) == 0) {
    fn(arg);
    return true;
  }
  if (error != nullptr) *error = t_error;
  return false;
}

void Forward(const mjModel& model, mjData& data) {
  RunMujoco("mj_forward", [&] { mj_forward(&model, &data); });
}

void Step(const mjModel& model, mjData& data) {
  RunMujoco("mj_step", [&] { mj_step(&model, &data); });
}

void Kinematics(const mjModel& model, mjData& data) {
  RunMujoco("mj_kinematics", [&] { mj_kinematics(&model, &data); });
}

std::vector<std::string> TakeWarnings() {
  std::vector<std::string> out;
  out.swap(t_warnings);
  return out;
}

std::string MujocoVersion() { return mj_versionString(); }

}  // namespace rsim::sim
