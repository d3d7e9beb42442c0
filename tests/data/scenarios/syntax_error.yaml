# Broken on purpose (tests/unit/scenario): not YAML (unclosed flow mapping).
name: broken
pool: {x_m: 5.4, y_m: 2.7}
tag_family: tag36h11
tape_width_m: 0.05
path:
  start: {x_m: 0.5, y_m: 1.35, heading_deg: 0
