# A short route for the teach-and-repeat tests: 22 m of straight sidewalk, red curb on the left, one
# hydrant and one light pole, and a box standing on the path (left out when teaching: --no-dynamic).
guidedog_scene: 1
name: short
seed: 4242
sidewalk:
  centerline: [[0, 0], [22, 0]]
  width_m: 2.0
  curb_side: left
curb:
  height_m: 0.14
  width_m: 0.15
  color: red
hydrants:
  - {pos: [6.0, 0.72]}
light_poles:
  - {pos: [17.0, 0.75], diameter_m: 0.2, height_m: 5.0}
boxes:
  - {pos: [11.5, 0.05], length_m: 0.45, width_m: 0.4, height_m: 0.5, yaw_deg: 5, color: blue}
walls:
  - {from: [-5.0, -4.5], to: [27.0, -4.5], height_m: 6.0}
light:
  sun_azimuth_deg: 210
  sun_elevation_deg: 50
  sun_irradiance: 1.0
  sky_irradiance: 0.35
odometry:
  wheel_diameter_ratio: 1.005
  wheelbase_ratio: 1.01
  slip_sigma_per_sqrt_m: 0.002
