# ODE simulation (pmpc_sim). Read by pmpc_sim's loadSimSettings(); every key is required.

control_period: 0.0025    # one lockstep step() = the 400 Hz controller tick [s]
# Physics steps per control period (dt = control_period / substeps). 3 -> 0.833 ms = 1.2 kHz
# (DESIGN.md: physics >= 1 kHz); the standing sink depth matches (m g / 4) / kp within 1 % on
# every preset (test_sim_world).
substeps: 3

ground:
  preset: hard            # hard {1e6, 100} | medium {1e5, 50} | soft {1e4, 30} (thesis Table 2.1) | custom
  kp: 1.0e6               # stiffness per contact point, used when preset is custom [N/m]
  kd: 100.0               # damping, used when preset is custom [N s/m]
friction: 0.7             # Coulomb coefficient (dContactApprox1) [-]

joint_damping: 0.0        # viscous joint damping [N m s/rad]
joint_friction: 0.0       # Coulomb joint friction [N m]

seed: 0                   # sensor noise and dropouts
noise:                    # Gaussian standard deviations of the measured fields (0: ground truth)
  base_position: 0.0      # [m]
  base_orientation: 0.0   # [rad]
  base_linear_velocity: 0.0   # [m/s]
  base_angular_velocity: 0.0  # [rad/s]
  joint_position: 0.0     # [rad]
  joint_velocity: 0.0     # [rad/s]
  gyroscope: 0.0          # [rad/s]
  accelerometer: 0.0      # [m/s^2]

stand:                    # joint PD of the stand controller: tau = kp (q_nom - q) - kd q_dot
  kp: 300.0               # [N m/rad]
  kd: 10.0                # [N m s/rad]

# Depth sensors on the base. Sensor frame: x along the optical axis, y left, z up; pose = position
# [m] and roll, pitch, yaw [rad] (R = Rz(yaw) Ry(pitch) Rx(roll)) in the base frame. The four
# cameras sit where the ANYmal C URDF has its depth cameras, pitched 30 deg down; the front and
# rear ones are moved just outside the face collision boxes (x = +-0.4145..0.5245), since rays that
# start inside the robot hit it and are dropped. Front/rear resolve ~1.6 cm at 1 m so that 20 cm
# stepping stones get enough points to be segmented (a ray costs ~0.2 us: ~9x real time with
# all four sensors at 20 Hz vs ~20x without).
depth_sensor_names: [front, rear, left, right]
depth_sensors:
  front:
    pattern: camera       # camera | dome
    position: [0.5300, 0.0, -0.0292]
    rpy: [0.0, 0.5236, 0.0]
    horizontal_rays: 96
    vertical_rays: 60
    horizontal_fov: 1.50  # [rad] (camera)
    vertical_fov: 1.00    # [rad] (camera)
    min_elevation: -1.2   # [rad] (dome)
    max_elevation: 0.2    # [rad] (dome)
    min_range: 0.1        # [m]
    max_range: 5.0        # [m]
    range_noise_std: 0.0  # [m]
    dropout_probability: 0.0
    rate: 20.0            # [Hz]
  rear:
    pattern: camera       # camera | dome
    position: [-0.5300, 0.0, -0.0292]
    rpy: [0.0, 0.5236, 3.14159265359]
    horizontal_rays: 96
    vertical_rays: 60
    horizontal_fov: 1.50  # [rad] (camera)
    vertical_fov: 1.00    # [rad] (camera)
    min_elevation: -1.2   # [rad] (dome)
    max_elevation: 0.2    # [rad] (dome)
    min_range: 0.1        # [m]
    max_range: 5.0        # [m]
    range_noise_std: 0.0  # [m]
    dropout_probability: 0.0
    rate: 20.0            # [Hz]
  left:
    pattern: camera       # camera | dome
    position: [0.0, 0.07646, 0.02905]
    rpy: [0.0, 0.5236, 1.57079632679]
    horizontal_rays: 32
    vertical_rays: 24
    horizontal_fov: 1.50  # [rad] (camera)
    vertical_fov: 1.00    # [rad] (camera)
    min_elevation: -1.2   # [rad] (dome)
    max_elevation: 0.2    # [rad] (dome)
    min_range: 0.1        # [m]
    max_range: 5.0        # [m]
    range_noise_std: 0.0  # [m]
    dropout_probability: 0.0
    rate: 20.0            # [Hz]
  right:
    pattern: camera       # camera | dome
    position: [0.0, -0.07646, 0.02905]
    rpy: [0.0, 0.5236, -1.57079632679]
    horizontal_rays: 32
    vertical_rays: 24
    horizontal_fov: 1.50  # [rad] (camera)
    vertical_fov: 1.00    # [rad] (camera)
    min_elevation: -1.2   # [rad] (dome)
    max_elevation: 0.2    # [rad] (dome)
    min_range: 0.1        # [m]
    max_range: 5.0        # [m]
    range_noise_std: 0.0  # [m]
    dropout_probability: 0.0
    rate: 20.0            # [Hz]
