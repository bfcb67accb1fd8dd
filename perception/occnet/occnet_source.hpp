#pragma once
// The `occnet` perception source: an OccNet-family checkpoint of `occloop train-occ`
// (source_options.path: its model.pt, the model config beside it) run on the observation's
// cameras, in either loop. It fills the scene estimate's occupancy (the openocc_v1 grid in the
// model's frame, so that the rasterizers see what a GT volume gives them) and BEV segmentation
// (segmentationFromLayers at source_options.score_threshold); the map comes from the observation,
// as for every source.
//
// Temporal state is the source's own: it keeps the last frame's OccNetState and hands it to the
// next frame, stepping it at the training queue's key-frame interval (kOccNetHistoryStep: frames
// closer than that reuse the older state and do not replace it, as a 10 Hz closed loop would).
// It drops the state when the observation's scene differs from the state's, when time goes back,
// or when more than kOccNetMaxHistoryGap has passed (samples that a resumed run skipped): that
// frame is a scene's first.
//
// Rows of one process with the same checkpoint share one model and its state (one forward pass
// per observation, whatever the number of rows reading it). The model runs on CUDA where libtorch
// has a GPU, else on the CPU.

#include <cstdint>

namespace occloop {

inline constexpr std::int64_t kOccNetHistoryStep = 500'000 - 1'000;  // us: a key frame (0.5 s), less a margin
inline constexpr std::int64_t kOccNetMaxHistoryGap = 1'000'000;      // us

void registerOccNetSource();

}  // namespace occloop
