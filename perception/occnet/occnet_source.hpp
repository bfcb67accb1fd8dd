#pragma once
// The `occnet` perception source: OccNet's occupancy, boxes and BEV segmentation from the
// observation's cameras. The name is registered so that experiments can list the row; until a
// trained model exists in this build, building the source fails with the reason, and the row is
// reported as missing (a known name that cannot run here), not as a configuration error.

namespace occloop {

void registerOccNetSource();

}  // namespace occloop
