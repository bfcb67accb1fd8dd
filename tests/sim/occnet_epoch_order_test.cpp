// train-occ's epoch order (occEpochOrder): every frame once an epoch in both modes; with
// data.temporal streams each scene in time order, the streams taking turns, so that a frame's
// previous frame came one turn of its stream earlier.

#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "sim/learn/occnet_training.hpp"

namespace occloop {
namespace {

// Scenes of the given lengths, in a frame set's layout (scene then time order, `previous` linked).
std::vector<OccFrame> scenesOf(const std::vector<int>& lengths) {
  std::vector<OccFrame> frames;
  for (std::size_t s = 0; s < lengths.size(); ++s) {
    for (int k = 0; k < lengths[s]; ++k) {
      OccFrame f;
      f.scene = "scene-" + std::to_string(s);
      f.previous = k == 0 ? -1 : static_cast<int>(frames.size()) - 1;
      frames.push_back(f);
    }
  }
  return frames;
}

TEST(OccEpochOrder, StreamsKeepEachSceneInTimeOrderAndTakeTurns) {
  const auto frames = scenesOf({5, 3, 7, 2, 4});
  OccExperimentConfig cfg;
  cfg.data.temporal = "streams";
  cfg.data.streams = 2;
  const auto order = occEpochOrder(frames, cfg, 0);
  std::vector<std::size_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  ASSERT_EQ(sorted.size(), frames.size());
  for (std::size_t i = 0; i < sorted.size(); ++i) EXPECT_EQ(sorted[i], i);  // every frame once
  std::map<std::string, int> last;  // each scene's frames in time order
  for (const std::size_t i : order) {
    const int prev = frames[i].previous;
    if (prev >= 0) EXPECT_EQ(last.at(frames[i].scene), prev) << i;
    last[frames[i].scene] = static_cast<int>(i);
  }
  // Two streams take turns: while both run, consecutive samples come from different scenes.
  EXPECT_NE(frames[order[0]].scene, frames[order[1]].scene);
  EXPECT_NE(frames[order[2]].scene, frames[order[3]].scene);
  EXPECT_EQ(occEpochOrder(frames, cfg, 0), order);  // seeded
  EXPECT_NE(occEpochOrder(frames, cfg, 1), order);  // another epoch, another deal
}

TEST(OccEpochOrder, TheQueueModeShufflesEveryFrame) {
  const auto frames = scenesOf({6, 6});
  OccExperimentConfig cfg;
  const auto order = occEpochOrder(frames, cfg, 3);
  std::vector<std::size_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i) EXPECT_EQ(sorted[i], i);
  EXPECT_FALSE(std::is_sorted(order.begin(), order.end()));
}

}  // namespace
}  // namespace occloop
