# Stress route: low sun and long shadows, two clouds, pedestrians on the sidewalk, a gray curb on the right
# with a gap (a driveway), and a box standing on the path after the bend.
guidedog_scene: 1
name: stress
seed: 777
sidewalk:
  centerline: [[0, 0], [35, 0], [55, -10]]
  width_m: 2.0
  curb_side: right
curb:
  height_m: 0.12
  width_m: 0.15
  color: gray
  gaps: [[18.0, 22.0]]
hydrants:
  - {pos: [9.0, -0.65]}
  - {pos: [42.759, -4.606]}
light_poles:
  - {pos: [26.0, -0.75], diameter_m: 0.22, height_m: 6.0}
  - {pos: [47.187, -6.932], diameter_m: 0.22, height_m: 6.0}
sewer_covers:
  - {pos: [14.0, 0.5], diameter_m: 0.6, handle_height_m: 0.06, yaw_deg: 20}
boxes:
  - {pos: [40.411, -2.594], length_m: 0.6, width_m: 0.5, height_m: 0.55, yaw_deg: -10, color: blue}
bins:
  - {pos: [30.0, 1.6], diameter_m: 0.55, height_m: 1.0, color: orange}
trees:
  - {pos: [5.0, 2.5]}
  - {pos: [16.0, 2.6], crown_radius_m: 1.6}
  - {pos: [29.0, 2.5]}
  - {pos: [45.957, -2.683]}
walls:
  - {from: [-5.0, 4.0], to: [36.0, 4.0], height_m: 8.0}
  - {from: [37.683, 3.13], to: [56.824, -6.44], height_m: 8.0}
markings:
  - {from: [0, -5.0], to: [34, -5.0], width_m: 0.12}
pedestrians:
  - {path: [[30, 0.3], [2, 0.3]], speed_m_s: 1.3, start_delay_s: 2, color: [0.6, 0.5, 0.1]}
  - {path: [[51.234, -7.782], [36, 0.6]], speed_m_s: 0.9, start_delay_s: 10, color: [0.5, 0.1, 0.4]}
  - {path: [[4, 1.6], [20, 1.6]], speed_m_s: 1.0, color: [0.2, 0.2, 0.2]}
light:
  sun_azimuth_deg: 100
  sun_elevation_deg: 12
  sun_irradiance: 1.2
  sky_irradiance: 0.3
  clouds:
    - {start_s: 8, ramp_s: 2, hold_s: 4, sun_factor: 0.6}
    - {start_s: 25, ramp_s: 4, hold_s: 8, sun_factor: 0.7}
odometry:
  wheel_diameter_ratio: 1.002
  wheelbase_ratio: 1.01
  slip_sigma_per_sqrt_m: 0.004
