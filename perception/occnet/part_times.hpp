#pragma once
// Wall time by named part, for the training-step benchmark's profile: a model or trainer given a
// PartTimes adds the seconds of each part it runs to it; without one (the default) nothing is
// timed. On a CUDA device each part synchronizes at its ends, so that its time is its own.

#include <string>
#include <utility>
#include <vector>

namespace occloop {

struct PartTimes {
  std::vector<std::pair<std::string, double>> seconds;  // in the order first seen
  bool synchronize_cuda = false;
  void add(const std::string& part, double s);
  double total() const;
};

// Times its own lifetime into `times` under `part` (nothing when `times` is null).
class TimedPart {
 public:
  TimedPart(PartTimes* times, std::string part);
  ~TimedPart();
  TimedPart(const TimedPart&) = delete;
  TimedPart& operator=(const TimedPart&) = delete;

 private:
  PartTimes* times_;
  std::string part_;
  double start_ = 0.0;
};

}  // namespace occloop
