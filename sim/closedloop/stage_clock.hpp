#pragma once
// Wall time per stage of a closed-loop episode (observe, plan, control, traffic, metrics, ...),
// summed over the episode in milliseconds.
//
//   auto obs = timedStage(stage_ms, "observe", [&] { return observe(...); });

#include <chrono>
#include <map>
#include <string>
#include <type_traits>

namespace occloop {

// Runs `f`, adds its wall time to `into[stage]` and returns what it returns.
template <class F>
auto timedStage(std::map<std::string, double>& into, const char* stage, F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto add = [&] { into[stage] += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count(); };
  if constexpr (std::is_void_v<decltype(f())>) {
    f();
    add();
  } else {
    auto r = f();
    add();
    return r;
  }
}

}  // namespace occloop
