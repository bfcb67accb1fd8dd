#pragma once
// The `occnet` perception source: an OccNet-family checkpoint of `occloop train-occ`
// (source_options.path: its model.pt, the model config beside it) run on the observation's
// cameras, in either loop. It fills the scene estimate's occupancy (the openocc_v1 grid in the
// model's frame, so that the rasterizers see what a GT volume gives them), BEV segmentation
// (segmentationFromLayers at source_options.score_threshold) and, with a detection head, the
// boxes it detects at or above that score (ego frame, each class's first nuScenes category); the
// map comes from the observation, as for every source.
//
// Temporal state is the source's own: it keeps the last frame's OccNetState and hands it to the
// next frame, stepping it at about the training queue's key-frame interval (0.5 s): a frame at
// least kOccNetHistoryStep after the state's replaces it; closer frames (a 10 Hz closed loop)
// use the older state and do not replace it. It drops the state when the observation's scene
// differs from the state's, when time goes back, or when the state is more than
// kOccNetMaxHistoryGap old (one skipped key frame, as a resumed run skips the samples it has):
// that frame is a scene's first. A closed loop replanning below about 1.3 Hz therefore runs
// every frame as a first one.
//
// Rows of one process with the same checkpoint share one model and its state (one forward pass
// per observation, whatever the number of rows reading it). The model runs on CUDA where libtorch
// has a GPU, else on the CPU.

#include <cstdint>
#include <memory>

namespace occloop {

class PerceptionSource;
struct SourceOptions;

inline constexpr const char* kOccNetSourceName = "occnet";

// us: nuScenes' key frames come 0.45-0.55 s apart, the synthetic ones 0.5 s.
inline constexpr std::int64_t kOccNetHistoryStep = 450'000;
inline constexpr std::int64_t kOccNetMaxHistoryGap = 750'000;

// The source for `options` (checks the checkpoint and its config; see above).
std::unique_ptr<PerceptionSource> makeOccNetSource(const SourceOptions& options);
// Adds it to the perception source registry as "occnet".
void registerOccNetSource();

}  // namespace occloop
