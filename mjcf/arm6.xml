<!--
  ftlab arm6: a 6R industrial manipulator with a wrist 6-axis force/torque sensor, a probe tool and a
  rigid workpiece.

  Modelled on the Universal Robots UR5e (reach 850 mm, payload 5 kg):
  - kinematics: UR's published DH parameters (d1 = 0.1625, a2 = -0.425, a3 = -0.3922, d4 = 0.1333,
    d5 = 0.0997, d6 = 0.0996 m), in the body-offset form of MuJoCo Menagerie's ur5e model;
  - link masses and inertias: UR's published URDF values (as used by MuJoCo Menagerie's ur5e.xml);
  - joint limits: UR5e ranges, +-2*pi on every joint except the elbow (+-pi, self-collision);
  - torque limits: UR's published maximum joint torques (150 N*m size-3, 28 N*m size-1 joints);
  - armature 0.1 kg*m^2: rotor inertia reflected through the gear, J_m*N^2 with J_m ~ 1e-5 kg*m^2 and
    a harmonic drive ratio N = 101 (the drive models use the same numbers);
  - viscous joint damping: gearbox friction, 2.0 N*m*s/rad (size 3) and 0.5 N*m*s/rad (size 1).
  Menagerie's damping of 200 stabilises its position servos; here the drives close the loops, so the
  mechanism keeps only its physical friction.

  FT sensor (an ATI Mini45-class sensor, 92 g, 45 mm): a welded body "ft_sensor" on the flange with
  site "ft_site" at its measuring plane. MuJoCo's force/torque sensors report the wrench that the
  parent (the flange) exerts on the child subtree (sensor + tool), in the site frame, torque about the
  site; the tool-side mass (sensor half + tool = 0.55 kg) must be subtracted by the user.

  Contact: the tool tip (a 10 mm sphere, condim 6 for torsional and rolling friction) touches a
  rigid workpiece block whose front face (x = 0.55 m, normal -x) and top (z = 0.45 m) are flat
  surfaces, with a spherical cap (the "dome", radius 0.15 m) standing out of the face. solref = (0.005 s, 1): critically damped contact with a 5 ms time constant, >= 5 physics
  steps at dt = 1 ms (MuJoCo needs >= 2 for stability); solimp = (0.95, 0.99, 0.001): the impedance
  reaches 0.99 within 1 mm of penetration, so contact is stiff and penetration stays sub-millimetre.
  Newton solver with elliptic friction cones: exact frictional contact, converges in a few
  iterations. Arm links collide with the environment only (contype 1 / conaffinity 0 on the arm,
  contype 0 / conaffinity 1 on the environment).
-->
<mujoco model="ftlab_arm6">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="Euler" solver="Newton" cone="elliptic" iterations="50"
          tolerance="1e-10" gravity="0 0 -9.81"/>
  <size njmax="150" nconmax="25"/>

  <visual>
    <global offwidth="1280" offheight="720" azimuth="135" elevation="-20"/>
    <quality shadowsize="2048" numslices="16" numstacks="8" numquads="2"/>
    <map force="0.01" torque="0.1"/>
  </visual>

  <default>
    <joint axis="0 1 0" range="-6.28319 6.28319" limited="true"/>
    <motor ctrllimited="true"/>
    <geom contype="1" conaffinity="0" condim="3" friction="0.8 0.005 0.0001" solref="0.005 1"
          solimp="0.95 0.99 0.001"/>
    <default class="size3">
      <joint armature="0.1" damping="2.0"/>
      <motor ctrlrange="-150 150"/>
    </default>
    <default class="size1">
      <joint armature="0.1" damping="0.5"/>
      <motor ctrlrange="-28 28"/>
    </default>
    <default class="env">
      <geom contype="0" conaffinity="1" condim="3" solref="0.005 1" solimp="0.95 0.99 0.001"/>
    </default>
  </default>

  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.30 0.33 0.36" rgb2="0.25 0.28 0.31"
             width="512" height="512"/>
    <material name="floor" texture="grid" texrepeat="8 8" reflectance="0.1"/>
    <material name="urblue" rgba="0.49 0.678 0.8 1"/>
    <material name="linkgray" rgba="0.82 0.82 0.82 1"/>
    <material name="black" rgba="0.08 0.08 0.08 1"/>
    <material name="sensor" rgba="0.75 0.6 0.2 1"/>
    <material name="tool" rgba="0.85 0.2 0.15 1"/>
    <material name="workpiece" rgba="0.45 0.55 0.4 1"/>
  </asset>

  <worldbody>
    <light name="key" pos="0.5 -1 2.5" dir="-0.2 0.4 -1" directional="true"/>
    <light name="fill" pos="-1 1 2" dir="0.4 -0.4 -1" directional="true" diffuse="0.3 0.3 0.3"/>
    <camera name="overview" pos="1.6 -1.4 1.1" xyaxes="0.66 0.75 0 -0.3 0.27 0.92"/>
    <camera name="contact" pos="0.75 -0.55 0.6" xyaxes="0.8 0.6 0 -0.15 0.2 0.97"/>
    <geom name="floor" class="env" type="plane" size="2 2 0.05" material="floor"/>
    <body name="workpiece" pos="0.65 0 0.225">
      <geom name="workpiece" class="env" type="box" size="0.1 0.3 0.225" material="workpiece"/>
      <!-- A curved workpiece on the face: a sphere of radius 0.15 m centred at (0.65, 0.15, 0.2)
           in W, 0.1 m behind the face, so its cap stands 50 mm out of it (apex at x = 0.50 m,
           outward normal -x there) and meets it on a circle of radius 0.112 m. Along the
           horizontal great circle z = 0.2 the normal turns about z, 1 rad per 0.15 m of path. -->
      <geom name="dome" class="env" type="sphere" size="0.15" pos="0 0.15 -0.025"
            material="workpiece"/>
    </body>
    <!-- Socket fixture on the workpiece top for torque operations: the tool tip seats in it and
         the weld "socket_seat" (inactive unless a scenario names it as its fixture) transmits any
         force and torque, with the same stiff contact parameters as the surfaces. -->
    <body name="socket" pos="0.6 0.0 0.45">
      <geom name="socket" type="cylinder" size="0.03 0.01" pos="0 0 0.01" contype="0"
            conaffinity="0" rgba="0.3 0.3 0.35 1"/>
    </body>

    <!-- Robot base: frame B of every base-frame quantity ftlab logs. -->
    <body name="base" pos="0 0 0">
      <inertial mass="4.0" pos="0 0 0" diaginertia="0.00443333156 0.00443333156 0.0072"/>
      <geom type="cylinder" size="0.075 0.04" pos="0 0 0.04" material="black" contype="0"/>
      <body name="shoulder_link" pos="0 0 0.163">
        <inertial mass="3.7" pos="0 0 0" diaginertia="0.0102675 0.0102675 0.00666"/>
        <joint name="shoulder_pan" class="size3" axis="0 0 1"/>
        <geom type="cylinder" size="0.06 0.07" pos="0 0 -0.03" material="urblue" contype="0"/>
        <body name="upper_arm_link" pos="0 0.138 0" quat="1 0 1 0">
          <inertial mass="8.393" pos="0 0 0.2125" diaginertia="0.133886 0.133886 0.0151074"/>
          <joint name="shoulder_lift" class="size3"/>
          <geom type="cylinder" size="0.06 0.07" pos="0 -0.03 0" quat="1 1 0 0" material="urblue"/>
          <geom type="capsule" size="0.05 0.2" pos="0 0 0.2125" material="linkgray"/>
          <body name="forearm_link" pos="0 -0.131 0.425">
            <inertial mass="2.275" pos="0 0 0.196" diaginertia="0.0311796 0.0311796 0.004095"/>
            <joint name="elbow" class="size3" range="-3.14159 3.14159"/>
            <geom type="cylinder" size="0.055 0.06" pos="0 0.06 0" quat="1 1 0 0" material="urblue"/>
            <geom type="capsule" size="0.038 0.18" pos="0 0 0.2" material="linkgray"/>
            <body name="wrist_1_link" pos="0 0 0.392" quat="1 0 1 0">
              <inertial mass="1.219" pos="0 0.127 0" diaginertia="0.0025599 0.0025599 0.0021942"/>
              <joint name="wrist_1" class="size1"/>
              <geom type="cylinder" size="0.04 0.06" pos="0 0.07 0" quat="1 1 0 0" material="urblue"/>
              <body name="wrist_2_link" pos="0 0.127 0">
                <inertial mass="1.219" pos="0 0 0.1" diaginertia="0.0025599 0.0025599 0.0021942"/>
                <joint name="wrist_2" class="size1" axis="0 0 1"/>
                <geom type="cylinder" size="0.04 0.05" pos="0 0 0.05" material="urblue"/>
                <body name="wrist_3_link" pos="0 0 0.1">
                  <inertial mass="0.1889" pos="0 0.0771683 0" quat="1 0 0 1"
                            diaginertia="0.000132134 9.90863e-05 9.90863e-05"/>
                  <joint name="wrist_3" class="size1"/>
                  <geom type="cylinder" size="0.04 0.04" pos="0 0.06 0" quat="1 1 0 0"
                        material="black"/>
                  <!-- Flange face: where loads on the robot (above the FT sensor) are applied. -->
                  <site name="flange" pos="0 0.1 0" quat="-1 1 0 0" size="0.006" rgba="0 0 1 1"/>
                  <!-- Welded FT sensor on the flange (wrist_3 +y); its z axis is the tool axis. -->
                  <body name="ft_sensor" pos="0 0.1 0" quat="-1 1 0 0">
                    <inertial mass="0.05" pos="0 0 0.008" diaginertia="1.5e-5 1.5e-5 2.5e-5"/>
                    <geom type="cylinder" size="0.0225 0.008" pos="0 0 0.008" material="sensor"
                          contype="0"/>
                    <site name="ft_site" pos="0 0 0.016" size="0.005" rgba="1 1 0 1"/>
                    <body name="tool" pos="0 0 0.016">
                      <inertial mass="0.5" pos="0 0 0.05" diaginertia="6e-4 6e-4 1.5e-4"/>
                      <geom name="tool_body" type="cylinder" size="0.02 0.05" pos="0 0 0.05"
                            material="tool"/>
                      <geom name="tool_tip" type="sphere" size="0.01" pos="0 0 0.11"
                            material="tool" condim="6" solref="0.005 1"
                            solimp="0.95 0.99 0.001"/>
                      <!-- Tool centre point at the tip surface; z (a) is the approach axis. -->
                      <site name="tcp" pos="0 0 0.12" size="0.004" rgba="0 1 0 1"/>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>

    <!-- A nut for screwing on the workpiece top (after the arm, so the arm's dofs stay 0-5): it
         turns about z on the hinge "nut_hinge" against viscous damping 0.5 N*m*s/rad and a
         friction torque (frictionloss) of 1 N*m, so a torque T about z turns it at
         (|T| - 1) / 0.5 rad/s. The tool engages it through the weld "nut_seat" (inactive unless a
         scenario names it as its fixture): a point contact's torsional friction cannot carry the
         torque. The nut is visual only (no collisions); the bar shows its angle. -->
    <body name="nut" pos="0.65 -0.15 0.45">
      <joint name="nut_hinge" type="hinge" axis="0 0 1" range="-100 100" limited="false"
             damping="0.5" frictionloss="1.0" armature="0.001"/>
      <inertial mass="0.05" pos="0 0 0.005" diaginertia="1e-5 1e-5 1e-5"/>
      <geom name="nut" type="cylinder" size="0.022 0.006" pos="0 0 0.006" contype="0"
            conaffinity="0" rgba="0.75 0.7 0.3 1"/>
      <geom name="nut_mark" type="box" size="0.03 0.004 0.003" pos="0 0 0.013" contype="0"
            conaffinity="0" rgba="0.2 0.2 0.2 1"/>
    </body>
  </worldbody>

  <equality>
    <weld name="socket_seat" body1="tool" body2="socket" active="false" solref="0.005 1"
          solimp="0.95 0.99 0.001"/>
    <weld name="nut_seat" body1="tool" body2="nut" active="false" solref="0.005 1"
          solimp="0.95 0.99 0.001"/>
  </equality>

  <actuator>
    <motor name="shoulder_pan" joint="shoulder_pan" class="size3"/>
    <motor name="shoulder_lift" joint="shoulder_lift" class="size3"/>
    <motor name="elbow" joint="elbow" class="size3"/>
    <motor name="wrist_1" joint="wrist_1" class="size1"/>
    <motor name="wrist_2" joint="wrist_2" class="size1"/>
    <motor name="wrist_3" joint="wrist_3" class="size1"/>
  </actuator>

  <sensor>
    <force name="ft_force" site="ft_site"/>
    <torque name="ft_torque" site="ft_site"/>
  </sensor>

  <keyframe>
    <key name="home" qpos="0 -1.5708 1.5708 -1.5708 -1.5708 0 0"/>
  </keyframe>
</mujoco>
