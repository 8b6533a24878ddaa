# Office floor, 40 x 30 m: a corridor (y 13.5..16.5) between nine rooms and an open-plan
# area with desks; two doors are closed. Format: components/simulator/README.md.
name: office
wall_height_m: 2.5
victim_scoring_radius_m: 1.0
radio: {path_loss_exponent: 1.6, noise_stddev_db: 2.0}
station: [0.8, 15]
robots:
  - {id: robot1, pose: [1.2, 14.4, 0]}
  - {id: robot2, pose: [1.2, 15.6, 0]}
  - {id: robot3, pose: [2.4, 14.4, 0]}
  - {id: robot4, pose: [2.4, 15.6, 0]}
walls:
  - {from: [0, 0], to: [40, 0]}
  - {from: [40, 0], to: [40, 30]}
  - {from: [40, 30], to: [0, 30]}
  - {from: [0, 30], to: [0, 0]}
  - {from: [8, 0], to: [8, 13.5]}
  - {from: [8, 16.5], to: [8, 30]}
  - {from: [16, 0], to: [16, 13.5]}
  - {from: [16, 16.5], to: [16, 30]}
  - {from: [24, 0], to: [24, 13.5]}
  - {from: [24, 16.5], to: [24, 30]}
  - {from: [32, 0], to: [32, 13.5]}
  - {from: [0, 13.5], to: [3.5, 13.5]}
  - {from: [4.5, 13.5], to: [11.5, 13.5]}
  - {from: [12.5, 13.5], to: [19.5, 13.5]}
  - {from: [20.5, 13.5], to: [27.5, 13.5]}
  - {from: [28.5, 13.5], to: [35.5, 13.5]}
  - {from: [36.5, 13.5], to: [40, 13.5]}
  - {from: [0, 16.5], to: [2, 16.5]}
  - {from: [3, 16.5], to: [10, 16.5]}
  - {from: [11, 16.5], to: [18, 16.5]}
  - {from: [19, 16.5], to: [26, 16.5]}
  - {from: [28, 16.5], to: [34, 16.5]}
  - {from: [36, 16.5], to: [40, 16.5]}
  - {from: [16, 8], to: [20.5, 8]}
  - {from: [21.5, 8], to: [24, 8]}
obstacles:
  - {box: {center: [34, 20], size: [1.6, 0.8]}}
  - {box: {center: [37, 20], size: [1.6, 0.8]}}
  - {box: {center: [34, 23], size: [1.6, 0.8]}}
  - {box: {center: [37, 23], size: [1.6, 0.8]}}
  - {box: {center: [34, 26], size: [1.6, 0.8]}}
  - {box: {center: [37, 26], size: [1.6, 0.8]}}
  - {box: {center: [4, 4], size: [1.2, 0.6]}}
  - {box: {center: [12, 24], size: [2, 1]}}
  - {box: {center: [28, 5], size: [0.8, 0.8]}}
  - {box: {center: [20, 27], size: [3, 0.6]}}
doors:
  - {id: door1, from: [3.5, 13.5], to: [4.5, 13.5], open: true}
  - {id: door2, from: [2, 16.5], to: [3, 16.5], open: true}
  - {id: door3, from: [11.5, 13.5], to: [12.5, 13.5], open: true}
  - {id: door4, from: [10, 16.5], to: [11, 16.5], open: true}
  - {id: door5, from: [19.5, 13.5], to: [20.5, 13.5], open: true}
  - {id: door6, from: [18, 16.5], to: [19, 16.5], open: false}
  - {id: door7, from: [27.5, 13.5], to: [28.5, 13.5], open: false}
  - {id: door8, from: [26, 16.5], to: [28, 16.5], open: true}
  - {id: door9, from: [35.5, 13.5], to: [36.5, 13.5], open: true}
  - {id: door10, from: [34, 16.5], to: [36, 16.5], open: true}
victims:
  - {id: victim1, position: [5, 10], yaw_rad: 0.3, posture: lying, appearance: 0}
  - {id: victim2, position: [13, 3], yaw_rad: 1.2, posture: sitting, appearance: 1}
  - {id: victim3, position: [22, 4], yaw_rad: -2, posture: lying, appearance: 2}
  - {id: victim4, position: [3.5, 26], yaw_rad: 0, posture: standing, appearance: 3}
  - {id: victim5, position: [27, 20], yaw_rad: 2.5, posture: sitting, appearance: 4}
  - {id: victim6, position: [37.5, 28], yaw_rad: -1, posture: lying, appearance: 5}
