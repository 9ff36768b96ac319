# Camera calibration site (thesis 3.2 and Fig 6.10): a plain plaza with the dog at the origin facing +x, green LED
# markers at surveyed positions, and a blue calibration line painted on the ground straight ahead.
# Markers 0-18 are seen by both mirrors, at elevations 6, 8, ..., 42 deg from Mirror A's focus (2.5 m away);
# markers 19-33 cover the rest of Mirror B's view, at -16..2 and 46..74 deg from Mirror B's focus (2.2 m away; the
# lowest few are also at the edge of Mirror A's view); all on the upper
# half of the ring, at spread azimuths, for the default mount (H 0.90 m, S -0.05 m, slant 35 deg).
guidedog_scene: 1
name: calibration
seed: 4242
sidewalk:
  centerline: [[-10, 0], [30, 0]]
  width_m: 6.0
  curb_side: right
  slab_m: 1.0
curb: {height_m: 0.12, color: gray}
markings:
  - {from: [0.4, 0.0], to: [8.0, 0.0], width_m: 0.05, color: blue}
light: {sun_azimuth_deg: 160, sun_elevation_deg: 60, sun_irradiance: 1.0, sky_irradiance: 0.4}
start_pose: {pos: [0, 0], heading_deg: 0}
markers:
  - {pos: [-0.324, 2.336, 1.746], radius_m: 0.03, color: [0.0, 1.0, 0.0], emission: 2.0}  # both 6 deg
  - {pos: [-0.956, 1.348, 2.800], radius_m: 0.03, color: [0.0, 1.0, 0.0], emission: 2.0}  # both 8 deg
  - {pos: [-1.103, -0.172, 3.161], radius_m: 0.03, color: [0.0, 1.0, 0.0], emission: 2.0}  # both 10 deg
  - {pos: [-0.683, -1.604, 2.710], radius_m: 0.03, color: [0.0, 1.0, 0.0], emission: 2.0}  # both 12 deg
  - {pos: [-0.208, 2.142, 2.180], radius_m: 0.03, color: [0.0, 1.0, 0.0], emission: 2.0}  # both 14 deg
  - {pos: [-0.735, 1.016, 3.079], radius_m: 0.03, color: [0.0, 1.0, 0.0], emission: 2.0}  # both 16 deg
  - {pos: [-0.751, -0.494, 3.248], radius_m: 0.03, color: [0.0, 1.0, 0.0], emission: 2.0}  # both 18 deg
  - {pos: [-0.234, -1.773, 2.653], radius_m: 0.03, color: [0.0, 1.0, 0.0], emission: 2.0}  # both 20 deg
  - {pos: [-0.064, 1.875, 2.553], radius_m: 0.03, color: [0.0, 1.0, 0.0], emission: 2.0}  # both 22 deg
  - {pos: [-0.470, 0.668, 3.272], radius_m: 0.03, color: [0.0, 1.0, 0.0], emission: 2.0}  # both 24 deg
  - {pos: [-0.363, -0.769, 3.258], radius_m: 0.03, color: [0.0, 1.0, 0.0], emission: 2.0}  # both 26 deg
  - {pos: [0.222, -1.851, 2.558], radius_m: 0.03, color: [0.0, 1.0, 0.0], emission: 2.0}  # both 28 deg
  - {pos: [0.111, 1.557, 2.849], radius_m: 0.03, color: [0.0, 1.0, 0.0], emission: 2.0}  # both 30 deg
  - {pos: [-0.166, 0.332, 3.375], radius_m: 0.03, color: [0.0, 1.0, 0.0], emission: 2.0}  # both 32 deg
  - {pos: [0.046, -0.973, 3.201], radius_m: 0.03, color: [0.0, 1.0, 0.0], emission: 2.0}  # both 34 deg
  - {pos: [0.663, -1.833, 2.443], radius_m: 0.03, color: [0.0, 1.0, 0.0], emission: 2.0}  # both 36 deg
  - {pos: [0.320, 1.213, 3.054], radius_m: 0.03, color: [0.0, 1.0, 0.0], emission: 2.0}  # both 38 deg
  - {pos: [0.168, 0.033, 3.390], radius_m: 0.03, color: [0.0, 1.0, 0.0], emission: 2.0}  # both 40 deg
  - {pos: [0.458, -1.092, 3.091], radius_m: 0.03, color: [0.0, 1.0, 0.0], emission: 2.0}  # both 42 deg
  - {pos: [-0.915, -1.901, 1.426], radius_m: 0.03, color: [0.0, 1.0, 0.0], emission: 2.0}  # B only -16 deg
  - {pos: [-1.406, 0.906, 2.322], radius_m: 0.03, color: [0.0, 1.0, 0.0], emission: 2.0}  # B only -13 deg
  - {pos: [-1.394, -0.597, 2.502], radius_m: 0.03, color: [0.0, 1.0, 0.0], emission: 2.0}  # B only -10 deg
  - {pos: [-0.788, -1.831, 1.835], radius_m: 0.03, color: [0.0, 1.0, 0.0], emission: 2.0}  # B only -7 deg
  - {pos: [-1.079, 1.163, 2.451], radius_m: 0.03, color: [0.0, 1.0, 0.0], emission: 2.0}  # B only -4 deg
  - {pos: [-1.164, -0.344, 2.772], radius_m: 0.03, color: [0.0, 1.0, 0.0], emission: 2.0}  # B only -1 deg
  - {pos: [-0.634, -1.684, 2.216], radius_m: 0.03, color: [0.0, 1.0, 0.0], emission: 2.0}  # B only 2 deg
  - {pos: [0.729, 0.962, 2.895], radius_m: 0.03, color: [0.0, 1.0, 0.0], emission: 2.0}  # B only 46 deg
  - {pos: [0.684, -0.049, 3.139], radius_m: 0.03, color: [0.0, 1.0, 0.0], emission: 2.0}  # B only 50 deg
  - {pos: [1.029, -0.882, 2.810], radius_m: 0.03, color: [0.0, 1.0, 0.0], emission: 2.0}  # B only 54 deg
  - {pos: [1.178, 0.839, 2.748], radius_m: 0.03, color: [0.0, 1.0, 0.0], emission: 2.0}  # B only 58 deg
  - {pos: [1.115, 0.090, 2.972], radius_m: 0.03, color: [0.0, 1.0, 0.0], emission: 2.0}  # B only 62 deg
  - {pos: [1.345, -0.526, 2.760], radius_m: 0.03, color: [0.0, 1.0, 0.0], emission: 2.0}  # B only 66 deg
  - {pos: [1.548, 0.601, 2.571], radius_m: 0.03, color: [0.0, 1.0, 0.0], emission: 2.0}  # B only 70 deg
  - {pos: [1.506, 0.126, 2.714], radius_m: 0.03, color: [0.0, 1.0, 0.0], emission: 2.0}  # B only 74 deg
