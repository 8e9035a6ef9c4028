# Excitation of the state estimator: the trunk sways over four
# feet in all six axes, then shifts over the RF-LH-RH support triangle, lifts
# LF by 8 cm, puts it down again and comes back. Times are script time (s);
# trunk = x, y, z (m), roll, pitch, yaw (rad) in the stance frame (the base
# frame of the nominal posture), feet offsets in the same frame.
urdf: robot/hyq.urdf
nominal_posture: home
kp: [400, 400, 400,  400, 400, 400,  400, 400, 400,  400, 400, 400]
kd: [12, 12, 12,  12, 12, 12,  12, 12, 12,  12, 12, 12]
decimation: 4
start_after_s: 1.5     # the landing from the initial drop is over by then

sways:                 # two frequencies, so the motion is not along one line
  - {start: 0.0, end: 12.0, frequency_hz: 0.5, ramp: 1.5, amplitude: [0.04, 0.0, 0.03, 0.0, 0.05, 0.0]}
  - {start: 0.0, end: 12.0, frequency_hz: 0.3, ramp: 1.5, amplitude: [0.0, 0.04, 0.0, 0.06, 0.0, 0.06]}

keyframes:
  - {t: 0.0}
  - {t: 12.0}
  - {t: 15.0, trunk: [-0.10, -0.09, 0.0, 0, 0, 0]}                       # CoM over RF-LH-RH
  - {t: 16.0, trunk: [-0.10, -0.09, 0.0, 0, 0, 0]}
  - {t: 17.5, trunk: [-0.10, -0.09, 0.0, 0, 0, 0], feet: {lf: [0.0, 0.0, 0.08]}, stance: [false, true, true, true]}
  - {t: 19.5, trunk: [-0.10, -0.09, 0.0, 0, 0, 0], feet: {lf: [0.0, 0.0, 0.08]}, stance: [false, true, true, true]}
  - {t: 21.5, trunk: [-0.10, -0.09, 0.0, 0, 0, 0]}                       # LF down again
  - {t: 22.5, trunk: [-0.10, -0.09, 0.0, 0, 0, 0]}
  - {t: 25.0}
