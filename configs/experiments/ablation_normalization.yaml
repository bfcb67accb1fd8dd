# The normalization ablation: what each safety-cost normalization does to collision and L2 for box,
# occupancy and full occupancy inputs. The weights are ST-P3's, which were set for its BEV
# segmentation (box) maps; the question is whether occupancy maps, with far more background in the
# safety term, need a normalization to be used with them.
experiment: compare.yaml
rows: ["Bbox GT", "Occupancy GT", "Occupancy GT (full)"]
grid:
  normalization.strategy: [none, max, density, rank]
