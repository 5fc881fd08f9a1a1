# Training and validation recordings only: every candidate feature instead of the configured ones
# (perception.launch all_features:=true, andabata_bringup's label_bench.launch recording:=FILE).
feature_extractor:
  features: [scatterness, linearness, surfaceness, normal_verticality, line_verticality, height_range,
             height_above_min, relative_height, height_above_sensor, context_height_above_min,
             context_height_range]
