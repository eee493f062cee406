#include "embodiments/registry.h"

#include <algorithm>

#include "core/error.h"

namespace rsim::embodiments {
namespace {

constexpr std::string_view kScripted = "scripted";

}  // namespace

TaskRegistration MakeTask(std::string name, TaskFactory task, ExpertFactory expert) {
  TaskRegistration t;
  t.expert = {"scripted_" + name, "the privileged scripted expert of task " + name, expert};
  t.name = std::move(name);
  t.create = task;
  return t;
}

Registry::Registry(std::vector<Embodiment> embodiments) : embodiments_(std::move(embodiments)) {
  std::sort(embodiments_.begin(), embodiments_.end(),
            [](const Embodiment& a, const Embodiment& b) { return a.name < b.name; });
  for (Embodiment& e : embodiments_) {
    std::sort(e.tasks.begin(), e.tasks.end(),
              [](const TaskRegistration& a, const TaskRegistration& b) { return a.name < b.name; });
    names_.emplace_back(e.name);
  }
}

const Embodiment& Registry::Find(std::string_view embodiment, const std::string& where) const {
  for (const Embodiment& e : embodiments_) {
    if (e.name == embodiment) return e;
  }
  ThrowUnknownChoice(where, "no embodiment '" + std::string(embodiment) + "'", embodiment, names_);
}

const TaskRegistration& Registry::FindTask(std::string_view embodiment,
                                           std::string_view task) const {
  const Embodiment& e = Find(embodiment);
  std::vector<std::string> names;
  for (const TaskRegistration& t : e.tasks) {
    if (t.name == task) return t;
    names.emplace_back(t.name);
  }
  ThrowUnknownChoice(
      "--task",
      "no task '" + std::string(task) + "' for embodiment '" + std::string(embodiment) + "'", task,
      names, "an embodiment with tasks");
}

const policies::PolicyEntry& Registry::FindPolicy(std::string_view name,
                                                  std::string_view embodiment,
                                                  std::string_view task) const {
  const TaskRegistration& registration = FindTask(embodiment, task);
  if (name == kScripted || name == registration.expert.name) return registration.expert;
  if (const policies::PolicyEntry* builtin = policies::FindBuiltinPolicy(name)) return *builtin;
  std::vector<std::string> names;
  for (const policies::PolicyEntry& entry : policies::BuiltinPolicies()) {
    names.emplace_back(entry.name);
  }
  names.emplace_back(registration.expert.name);
  names.emplace_back(kScripted);
  std::sort(names.begin(), names.end());
  for (const Embodiment& e : embodiments_) {
    for (const TaskRegistration& t : e.tasks) {
      if (t.expert.name != name) continue;
      Diagnostic d =
          UnknownChoice("--policy",
                        "policy '" + std::string(name) + "' serves task '" + std::string(t.name) +
                            "' of " + std::string(e.name) + ", not '" + std::string(task) + "'",
                        name, names);
      d.hint.clear();
      throw InputError({d});
    }
  }
  ThrowUnknownChoice("--policy",
                     "no policy '" + std::string(name) + "' for task '" + std::string(task) + "'",
                     name, names);
}

}  // namespace rsim::embodiments
