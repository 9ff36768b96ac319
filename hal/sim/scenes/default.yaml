# The default route: 67.7 m of sidewalk with one bend, red curb on the left (road side), two hydrants,
# three light poles, a sewer cover with raised handles, a box on the path and a pedestrian crossing. GCS metres; the dog starts at the origin facing +x.
guidedog_scene: 1
name: default
seed: 20261213
sidewalk:
  centerline: [[0, 0], [40, 0], [65, 12]]
  width_m: 2.0
  curb_side: left
  slab_m: 0.5
curb:
  height_m: 0.14
  width_m: 0.15
  color: red
hydrants:
  - {pos: [12.0, 0.72]}
  - {pos: [50.506, 5.842]}
light_poles:
  - {pos: [20.0, 0.75], diameter_m: 0.2, height_m: 5.0}
  - {pos: [35.0, 0.75], diameter_m: 0.2, height_m: 5.0}
  - {pos: [57.706, 9.331], diameter_m: 0.2, height_m: 5.0}
sewer_covers:
  - {pos: [27.0, -0.7], diameter_m: 0.6, handle_height_m: 0.05}
bins:
  - {pos: [55.073, 5.571], diameter_m: 0.5, height_m: 0.9, color: green}
trees:
  - {pos: [8.0, -2.6]}
  - {pos: [30.0, -2.6]}
  - {pos: [48.337, 1.118]}
  - {pos: [58.254, 5.878]}
walls:
  - {from: [-5.0, -4.5], to: [41.5, -4.5], height_m: 6.0}
  - {from: [43.3, -3.408], to: [67.19, 8.06], height_m: 6.0}
markings:
  # dashed lane line on the road, and a yellow painted stripe across the sidewalk (flat: not an obstacle)
  - {from: [-3, 5.0], to: [1, 5.0], width_m: 0.12}
  - {from: [5, 5.0], to: [9, 5.0], width_m: 0.12}
  - {from: [13, 5.0], to: [17, 5.0], width_m: 0.12}
  - {from: [21, 5.0], to: [25, 5.0], width_m: 0.12}
  - {from: [29, 5.0], to: [33, 5.0], width_m: 0.12}
  - {from: [37.836, 4.508], to: [62.809, 16.494], width_m: 0.12}
  - {from: [16.0, -1.0], to: [16.0, 1.0], width_m: 0.3, color: yellow}
pedestrians:
  - {path: [[2, -2.0], [38, -2.0]], speed_m_s: 1.1, color: [0.15, 0.3, 0.55]}
  # crossing the sidewalk (and the road) after the bend, back and forth
  - {path: [[47.58, -5.03], [42.40, 5.79]], speed_m_s: 1.2, start_delay_s: 20, color: [0.5, 0.2, 0.15]}
boxes:
  # a box someone left on the path (not there when the route was taught: teach with --no-dynamic)
  - {pos: [30.5, 0.05], length_m: 0.5, width_m: 0.4, height_m: 0.45, yaw_deg: 8, color: blue}
light:
  sun_azimuth_deg: 210
  sun_elevation_deg: 50
  sun_irradiance: 1.0
  sky_irradiance: 0.35
  clouds:
    - {start_s: 40, ramp_s: 3, hold_s: 6, sun_factor: 0.45}
odometry:
  # the issue's systematic errors: 0.5 % wheel-diameter mismatch, 1 % wheelbase, and random slip
  wheel_diameter_ratio: 1.005
  wheelbase_ratio: 1.01
  slip_sigma_per_sqrt_m: 0.002
