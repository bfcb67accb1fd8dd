# The ST-P3 GRU refiner: the only planning code that includes torch.
occloop_library(occloop_gru
  SOURCES
    gru_refiner.cpp
  PUBLIC
    occloop_planning ${TORCH_LIBRARIES}
)
