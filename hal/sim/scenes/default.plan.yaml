# Scripted drive of the default route on odometry alone (the stand-in for teach-and-repeat, issue 5).
guidedog_drive_plan: 1
steps:
  - snapshot: {name: omni_start}
  - forward: {distance_m: 11.0, speed_m_s: 0.8}
  - snapshot: {name: omni_hydrant1}
  - forward: {distance_m: 8.0, speed_m_s: 0.8}
  - snapshot: {name: omni_pole1}
  - forward: {distance_m: 21.0, speed_m_s: 0.8}
  - snapshot: {name: omni_bend}
  - turn: {angle_deg: 25.64, rate_deg_s: 30}
  - forward: {distance_m: 10.0, speed_m_s: 0.8}
  - snapshot: {name: omni_hydrant2}
  - forward: {distance_m: 16.5, speed_m_s: 0.8}
  - snapshot: {name: omni_end}
