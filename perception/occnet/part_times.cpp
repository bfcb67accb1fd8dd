#include "perception/occnet/part_times.hpp"

#include <torch/cuda.h>

#include <chrono>

namespace occloop {

namespace {
double now(const PartTimes& times) {
  if (times.synchronize_cuda) torch::cuda::synchronize();
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

void PartTimes::add(const std::string& part, double s) {
  for (auto& [name, total] : seconds) {
    if (name == part) {
      total += s;
      return;
    }
  }
  seconds.emplace_back(part, s);
}

double PartTimes::total() const {
  double sum = 0.0;
  for (const auto& entry : seconds) sum += entry.second;
  return sum;
}

TimedPart::TimedPart(PartTimes* times, std::string part) : times_(times), part_(std::move(part)) {
  if (times_) start_ = now(*times_);
}

TimedPart::~TimedPart() {
  if (times_) times_->add(part_, now(*times_) - start_);
}

}  // namespace occloop
