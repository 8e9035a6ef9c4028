<?xml version="1.0"?>
<!-- HyQ, written for this project from the published model figures
     (IIT DLS lab's hyq-description, Apache-2.0; docs/robot_model.md). SI
     units. Every actuated joint rotates about its local z axis.
     Collision shapes of the trunk, hip assemblies and upper legs are simple
     primitives sized to the links (the lab uses meshes); the lower legs and the
     point feet are as published. Contact settings (friction, stiffness) are
     the simulator's, in config/sim.yaml. -->
<robot name="hyq">
  <link name="base_link"/>
  <joint name="floating_base_to_trunk" type="fixed">
    <parent link="base_link"/>
    <child link="trunk"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="trunk">
    <inertial>
      <origin xyz="0.01 0.0 0.00358" rpy="0 0 0"/>
      <mass value="58.96"/>
      <inertia ixx="1.5725937" iyy="8.5015928" izz="9.1954911" ixy="0.028375" ixz="-0.203139" iyz="-0.004462"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.95 0.30 0.16"/></geometry>
    </collision>
  </link>

  <!-- lf: reflect_hip +1, reflect_upper +1, reflect_front +1, knee bent backward 1 -->
  <joint name="lf_haa_joint" type="revolute">
    <parent link="trunk"/>
    <child link="lf_hipassembly"/>
    <origin xyz="0.3735 0.207 0.0" rpy="0.0 1.5707963267948966 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.2217304763960306" upper="0.4363323129985824" effort="150.0" velocity="12.0"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <link name="lf_hipassembly">
    <inertial>
      <origin xyz="0.04263 0.0 0.16931" rpy="0 0 0"/>
      <mass value="2.93"/>
      <inertia ixx="0.05071" iyy="0.05486" izz="0.00571" ixy="-4e-05" ixz="-0.00159" iyz="-5e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.04 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.045" length="0.08"/></geometry>
    </collision>
  </link>
  <joint name="lf_hfe_joint" type="revolute">
    <parent link="lf_hipassembly"/>
    <child link="lf_upperleg"/>
    <origin xyz="0.08 0 0" rpy="1.5707963267948966 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8726646259971648" upper="1.2217304763960306" effort="150.0" velocity="12.0"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <link name="lf_upperleg">
    <inertial>
      <origin xyz="0.15074 -0.02625 0.0" rpy="0 0 0"/>
      <mass value="2.638"/>
      <inertia ixx="0.00368" iyy="0.02719" izz="0.02811" ixy="-0.00302" ixz="0.0001" iyz="2e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.175 0 0" rpy="0 -1.5707963267948966 0"/>
      <geometry><cylinder radius="0.03" length="0.25"/></geometry>
    </collision>
  </link>
  <joint name="lf_kfe_joint" type="revolute">
    <parent link="lf_upperleg"/>
    <child link="lf_lowerleg"/>
    <origin xyz="0.35 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.443460952792061" upper="-0.3490658503988659" effort="150.0" velocity="12.0"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <link name="lf_lowerleg">
    <inertial>
      <origin xyz="0.1254 4e-05 -0.0001" rpy="0 0 0"/>
      <mass value="0.881"/>
      <inertia ixx="0.00047" iyy="0.01256" izz="0.01233" ixy="6e-05" ixz="-1e-05" iyz="0.0"/>
    </inertial>
    <collision>
      <origin xyz="0.1705 0 0" rpy="0 -1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02" length="0.341"/></geometry>
    </collision>
  </link>
  <joint name="lf_foot_joint" type="fixed">
    <parent link="lf_lowerleg"/>
    <child link="lf_foot"/>
    <origin xyz="0.341 0 0" rpy="1.5707963267948966 0.0 -1.5707963267948966"/>
  </joint>
  <link name="lf_foot">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02175"/></geometry>
    </collision>
  </link>

  <!-- rf: reflect_hip -1, reflect_upper -1, reflect_front +1, knee bent backward 1 -->
  <joint name="rf_haa_joint" type="revolute">
    <parent link="trunk"/>
    <child link="rf_hipassembly"/>
    <origin xyz="0.3735 -0.207 0.0" rpy="0.0 1.5707963267948966 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.2217304763960306" upper="0.4363323129985824" effort="150.0" velocity="12.0"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <link name="rf_hipassembly">
    <inertial>
      <origin xyz="0.04263 0.0 -0.16931" rpy="0 0 0"/>
      <mass value="2.93"/>
      <inertia ixx="0.05071" iyy="0.05486" izz="0.00571" ixy="4e-05" ixz="0.00159" iyz="-5e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.04 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.045" length="0.08"/></geometry>
    </collision>
  </link>
  <joint name="rf_hfe_joint" type="revolute">
    <parent link="rf_hipassembly"/>
    <child link="rf_upperleg"/>
    <origin xyz="0.08 0 0" rpy="-1.5707963267948966 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8726646259971648" upper="1.2217304763960306" effort="150.0" velocity="12.0"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <link name="rf_upperleg">
    <inertial>
      <origin xyz="0.15074 -0.02625 0.0" rpy="0 0 0"/>
      <mass value="2.638"/>
      <inertia ixx="0.00368" iyy="0.02719" izz="0.02811" ixy="-0.00302" ixz="0.0001" iyz="2e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.175 0 0" rpy="0 -1.5707963267948966 0"/>
      <geometry><cylinder radius="0.03" length="0.25"/></geometry>
    </collision>
  </link>
  <joint name="rf_kfe_joint" type="revolute">
    <parent link="rf_upperleg"/>
    <child link="rf_lowerleg"/>
    <origin xyz="0.35 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.443460952792061" upper="-0.3490658503988659" effort="150.0" velocity="12.0"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <link name="rf_lowerleg">
    <inertial>
      <origin xyz="0.1254 4e-05 -0.0001" rpy="0 0 0"/>
      <mass value="0.881"/>
      <inertia ixx="0.00047" iyy="0.01256" izz="0.01233" ixy="6e-05" ixz="-1e-05" iyz="0.0"/>
    </inertial>
    <collision>
      <origin xyz="0.1705 0 0" rpy="0 -1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02" length="0.341"/></geometry>
    </collision>
  </link>
  <joint name="rf_foot_joint" type="fixed">
    <parent link="rf_lowerleg"/>
    <child link="rf_foot"/>
    <origin xyz="0.341 0 0" rpy="1.5707963267948966 0.0 -1.5707963267948966"/>
  </joint>
  <link name="rf_foot">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02175"/></geometry>
    </collision>
  </link>

  <!-- lh: reflect_hip -1, reflect_upper +1, reflect_front -1, knee bent backward 0 -->
  <joint name="lh_haa_joint" type="revolute">
    <parent link="trunk"/>
    <child link="lh_hipassembly"/>
    <origin xyz="-0.3735 0.207 0.0" rpy="0.0 1.5707963267948966 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.2217304763960306" upper="0.4363323129985824" effort="150.0" velocity="12.0"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <link name="lh_hipassembly">
    <inertial>
      <origin xyz="0.04263 0.0 -0.16931" rpy="0 0 0"/>
      <mass value="2.93"/>
      <inertia ixx="0.05071" iyy="0.05486" izz="0.00571" ixy="4e-05" ixz="0.00159" iyz="-5e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.04 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.045" length="0.08"/></geometry>
    </collision>
  </link>
  <joint name="lh_hfe_joint" type="revolute">
    <parent link="lh_hipassembly"/>
    <child link="lh_upperleg"/>
    <origin xyz="0.08 0 0" rpy="1.5707963267948966 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.2217304763960306" upper="0.8726646259971648" effort="150.0" velocity="12.0"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <link name="lh_upperleg">
    <inertial>
      <origin xyz="0.15074 0.02625 0.0" rpy="0 0 0"/>
      <mass value="2.638"/>
      <inertia ixx="0.00368" iyy="0.02719" izz="0.02811" ixy="0.00302" ixz="-0.0001" iyz="2e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.175 0 0" rpy="0 -1.5707963267948966 0"/>
      <geometry><cylinder radius="0.03" length="0.25"/></geometry>
    </collision>
  </link>
  <joint name="lh_kfe_joint" type="revolute">
    <parent link="lh_upperleg"/>
    <child link="lh_lowerleg"/>
    <origin xyz="0.35 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.3490658503988659" upper="2.443460952792061" effort="150.0" velocity="12.0"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <link name="lh_lowerleg">
    <inertial>
      <origin xyz="0.1254 -4e-05 0.0001" rpy="0 0 0"/>
      <mass value="0.881"/>
      <inertia ixx="0.00047" iyy="0.01256" izz="0.01233" ixy="-6e-05" ixz="1e-05" iyz="0.0"/>
    </inertial>
    <collision>
      <origin xyz="0.1705 0 0" rpy="0 -1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02" length="0.341"/></geometry>
    </collision>
  </link>
  <joint name="lh_foot_joint" type="fixed">
    <parent link="lh_lowerleg"/>
    <child link="lh_foot"/>
    <origin xyz="0.341 0 0" rpy="1.5707963267948966 0.0 -1.5707963267948966"/>
  </joint>
  <link name="lh_foot">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02175"/></geometry>
    </collision>
  </link>

  <!-- rh: reflect_hip +1, reflect_upper -1, reflect_front -1, knee bent backward 0 -->
  <joint name="rh_haa_joint" type="revolute">
    <parent link="trunk"/>
    <child link="rh_hipassembly"/>
    <origin xyz="-0.3735 -0.207 0.0" rpy="0.0 1.5707963267948966 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.2217304763960306" upper="0.4363323129985824" effort="150.0" velocity="12.0"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <link name="rh_hipassembly">
    <inertial>
      <origin xyz="0.04263 0.0 0.16931" rpy="0 0 0"/>
      <mass value="2.93"/>
      <inertia ixx="0.05071" iyy="0.05486" izz="0.00571" ixy="-4e-05" ixz="-0.00159" iyz="-5e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.04 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.045" length="0.08"/></geometry>
    </collision>
  </link>
  <joint name="rh_hfe_joint" type="revolute">
    <parent link="rh_hipassembly"/>
    <child link="rh_upperleg"/>
    <origin xyz="0.08 0 0" rpy="-1.5707963267948966 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.2217304763960306" upper="0.8726646259971648" effort="150.0" velocity="12.0"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <link name="rh_upperleg">
    <inertial>
      <origin xyz="0.15074 0.02625 0.0" rpy="0 0 0"/>
      <mass value="2.638"/>
      <inertia ixx="0.00368" iyy="0.02719" izz="0.02811" ixy="0.00302" ixz="-0.0001" iyz="2e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.175 0 0" rpy="0 -1.5707963267948966 0"/>
      <geometry><cylinder radius="0.03" length="0.25"/></geometry>
    </collision>
  </link>
  <joint name="rh_kfe_joint" type="revolute">
    <parent link="rh_upperleg"/>
    <child link="rh_lowerleg"/>
    <origin xyz="0.35 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.3490658503988659" upper="2.443460952792061" effort="150.0" velocity="12.0"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <link name="rh_lowerleg">
    <inertial>
      <origin xyz="0.1254 -4e-05 0.0001" rpy="0 0 0"/>
      <mass value="0.881"/>
      <inertia ixx="0.00047" iyy="0.01256" izz="0.01233" ixy="-6e-05" ixz="1e-05" iyz="0.0"/>
    </inertial>
    <collision>
      <origin xyz="0.1705 0 0" rpy="0 -1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02" length="0.341"/></geometry>
    </collision>
  </link>
  <joint name="rh_foot_joint" type="fixed">
    <parent link="rh_lowerleg"/>
    <child link="rh_foot"/>
    <origin xyz="0.341 0 0" rpy="1.5707963267948966 0.0 -1.5707963267948966"/>
  </joint>
  <link name="rh_foot">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02175"/></geometry>
    </collision>
  </link>
</robot>
