#pragma once

// MuJoCo reports errors through a log handler and assumes the error call never returns. rsim
// installs a handler that jumps back to the innermost CallGuarded() on the same thread, so a
// MuJoCo error (for example an arena too small for the step) becomes a returned error instead
// of a process exit. Every MuJoCo call that can raise an error runs inside CallGuarded().

#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "core/error.h"

namespace rsim::sim {

// Installs rsim's MuJoCo log handler (idempotent, thread-safe). Warnings are kept per thread
// (TakeWarnings); errors outside a guard are printed and counted, never exit the process.
void InstallMujocoLogHandler();

// Runs fn(arg). Returns true if it finished; false if MuJoCo raised an error inside it, with the
// message in *error. The thread's guard is restored on every way out, an exception thrown by
// `fn` included. `fn` must hold MuJoCo C calls only: a longjmp skips the destructors of anything
// alive between its entry and the MuJoCo call, and C++ that can throw belongs outside.
bool CallGuarded(void (*fn)(void*), void* arg, std::string* error);

// Convenience for a callable with no captures needing destruction, e.g. [&] { mj_step(m, d); }.
template <typename Fn>
bool Guarded(Fn& fn, std::string* error) {
  return CallGuarded([](void* p) { (*static_cast<Fn*>(p))(); }, &fn, error);
}

// A MuJoCo error raised inside a guarded call, rethrown as an exception once outside it.
class MujocoError : public Error {
 public:
  using Error::Error;
};

// Runs `fn` (MuJoCo C calls only) guarded. Throws MujocoError "WHAT: MuJoCo's message".
template <typename Fn>
void RunMujoco(const char* what, Fn&& fn) {
  std::string error;
  if (!Guarded(fn, &error)) throw MujocoError(std::string(what) + ": " + error);
}

// mj_forward, mj_step and mj_kinematics under a guard; each throws MujocoError.
void Forward(const mjModel& model, mjData& data);
void Step(const mjModel& model, mjData& data);
void Kinematics(const mjModel& model, mjData& data);

// The MuJoCo warning messages logged on this thread since the last call.
std::vector<std::string> TakeWarnings();

// "3.17.0": the version of the loaded libmujoco.
std::string MujocoVersion();

}  // namespace rsim::sim
