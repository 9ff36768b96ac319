# Camera calibration site (thesis 3.2 and Fig 6.10): a plain plaza, 40 coloured markers at surveyed positions
# in rings of equal angle from the optical axis (the dog at the origin facing +x), all seen by both mirrors,
# and a blue calibration line painted on the ground straight ahead.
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
  - {pos: [1.871, -2.22, 1.519], radius_m: 0.035, color: green}
  - {pos: [2.462, -1.625, 0.675], radius_m: 0.035, color: green}
  - {pos: [2.803, -0.595, 0.188], radius_m: 0.035, color: green}
  - {pos: [2.803, 0.595, 0.188], radius_m: 0.035, color: green}
  - {pos: [2.462, 1.625, 0.675], radius_m: 0.035, color: green}
  - {pos: [1.871, 2.22, 1.519], radius_m: 0.035, color: green}
  - {pos: [1.188, 2.22, 2.493], radius_m: 0.035, color: green}
  - {pos: [0.598, 1.625, 3.337], radius_m: 0.035, color: green}
  - {pos: [0.256, 0.595, 3.824], radius_m: 0.035, color: green}
  - {pos: [0.256, -0.595, 3.824], radius_m: 0.035, color: green}
  - {pos: [0.598, -1.625, 3.337], radius_m: 0.035, color: green}
  - {pos: [1.188, -2.22, 2.493], radius_m: 0.035, color: green}
  - {pos: [1.349, -2.175, 1.168], radius_m: 0.035, color: orange}
  - {pos: [1.928, -1.592, 0.341], radius_m: 0.035, color: orange}
  - {pos: [1.928, 1.592, 0.341], radius_m: 0.035, color: orange}
  - {pos: [1.349, 2.175, 1.168], radius_m: 0.035, color: orange}
  - {pos: [0.681, 2.175, 2.123], radius_m: 0.035, color: orange}
  - {pos: [0.102, 1.592, 2.95], radius_m: 0.035, color: orange}
  - {pos: [-0.233, 0.583, 3.427], radius_m: 0.035, color: orange}
  - {pos: [-0.233, -0.583, 3.427], radius_m: 0.035, color: orange}
  - {pos: [0.102, -1.592, 2.95], radius_m: 0.035, color: orange}
  - {pos: [0.681, -2.175, 2.123], radius_m: 0.035, color: orange}
  - {pos: [0.873, -1.997, 0.893], radius_m: 0.035, color: blue}
  - {pos: [1.405, -1.462, 0.134], radius_m: 0.035, color: blue}
  - {pos: [1.405, 1.462, 0.134], radius_m: 0.035, color: blue}
  - {pos: [0.873, 1.997, 0.893], radius_m: 0.035, color: blue}
  - {pos: [0.259, 1.997, 1.77], radius_m: 0.035, color: blue}
  - {pos: [-0.272, 1.462, 2.529], radius_m: 0.035, color: blue}
  - {pos: [-0.579, 0.535, 2.967], radius_m: 0.035, color: blue}
  - {pos: [-0.579, -0.535, 2.967], radius_m: 0.035, color: blue}
  - {pos: [-0.272, -1.462, 2.529], radius_m: 0.035, color: blue}
  - {pos: [0.259, -1.997, 1.77], radius_m: 0.035, color: blue}
  - {pos: [0.527, -1.903, 0.682], radius_m: 0.035, color: white}
  - {pos: [0.527, 1.903, 0.682], radius_m: 0.035, color: white}
  - {pos: [-0.058, 1.903, 1.517], radius_m: 0.035, color: white}
  - {pos: [-0.564, 1.393, 2.24], radius_m: 0.035, color: white}
  - {pos: [-0.857, 0.51, 2.658], radius_m: 0.035, color: white}
  - {pos: [-0.857, -0.51, 2.658], radius_m: 0.035, color: white}
  - {pos: [-0.564, -1.393, 2.24], radius_m: 0.035, color: white}
  - {pos: [-0.058, -1.903, 1.517], radius_m: 0.035, color: white}
