# The ST-P3 GRU refiner and learned cost volume: the only planning code that includes torch.
occloop_library(occloop_gru
  SOURCES
    gru_refiner.cpp
    learned_cost_volume.cpp
  PUBLIC
    occloop_planning ${TORCH_LIBRARIES}
)
