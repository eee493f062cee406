#pragma once

// MuJoCo reports errors through a log handler and assumes the error call never returns. rsim
// installs a handler that jumps back to the innermost CallGuarded() on the same thread, so a
// MuJoCo error (for example an arena too small for the step) becomes a returned error instead
// of a process exit. Every MuJoCo call that can raise an error runs inside CallGuarded().

#include <string>
#include <vector>

#include <mujoco/mujoco.h>

namespace rsim::sim {

// Installs rsim's MuJoCo log handler (idempotent, thread-safe). Warnings are kept per thread
// (TakeWarnings); errors outside a guard are printed and counted, never exit the process.
void InstallMujocoLogHandler();

// Runs fn(arg). Returns true if it finished; false if MuJoCo raised an error inside it, with the
// message in *error. `fn` must not own objects with destructors between its entry and the MuJoCo
// call (a longjmp skips them): keep it a thin trampoline.
bool CallGuarded(void (*fn)(void*), void* arg, std::string* error);

// Convenience for a callable with no captures needing destruction, e.g. [&] { mj_step(m, d); }.
template <typename Fn>
bool Guarded(Fn& fn, std::string* error) {
  return CallGuarded([](void* p) { (*static_cast<Fn*>(p))(); }, &fn, error);
}

// The MuJoCo warning messages logged on this thread since the last call.
std::vector<std::string> TakeWarnings();

// "3.17.0": the version of the loaded libmujoco.
std::string MujocoVersion();

}  // namespace rsim::sim
