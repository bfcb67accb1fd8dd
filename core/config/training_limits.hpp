#pragma once
// Bounds of the optimizer settings of the learned parts: they reach torch as float32, where a
// value like 1e308 overflows ("value cannot be converted to type float without overflow").

namespace occloop {

inline constexpr double kMaxOptimizerSetting = 1e6;  // learning rate, weight decay, gradient clip

}  // namespace occloop
