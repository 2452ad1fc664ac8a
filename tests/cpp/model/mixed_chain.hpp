#pragma once
// Test robot for the dynamics algorithms: every kind of link the chain walk must handle.

namespace surfctl::test {

// Revolute, prismatic (turned axis), a fixed link with mass on the chain, revolute about a
// skew axis, prismatic; link3 carries a payload on a branch off the chain.
inline const char* const kMixedChainUrdf = R"(<robot name="mixed">
  <link name="base"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0.1 0 0.2"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
  <link name="l1"><inertial><origin xyz="0.05 0.02 0.1"/><mass value="3"/>
    <inertia ixx="0.03" iyy="0.02" izz="0.01" ixy="0.001" ixz="-0.002" iyz="0.0005"/></inertial></link>
  <joint name="j2" type="prismatic"><parent link="l1"/><child link="l2"/><origin xyz="0 0.1 0.3" rpy="0.3 -0.4 0.2"/>
    <axis xyz="1 0 0"/><limit lower="-0.4" upper="0.4" velocity="1" effort="1"/></joint>
  <link name="l2"><inertial><origin xyz="0.2 0 0.01" rpy="0.1 0.2 0.3"/><mass value="2"/>
    <inertia ixx="0.004" iyy="0.05" izz="0.05" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="bracket" type="fixed"><parent link="l2"/><child link="l2b"/><origin xyz="0.4 0 0" rpy="0 0.7 0"/></joint>
  <link name="l2b"><inertial><origin xyz="0 0.03 0.05"/><mass value="0.8"/>
    <inertia ixx="0.002" iyy="0.003" izz="0.001" ixy="0.0002" ixz="0" iyz="0.0001"/></inertial></link>
  <joint name="j3" type="revolute"><parent link="l2b"/><child link="l3"/><origin xyz="0 0 0.1"/>
    <axis xyz="0 1 1"/><limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
  <link name="l3"><inertial><origin xyz="0 0 0.15"/><mass value="1.2"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.002" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="mount" type="fixed"><parent link="l3"/><child link="payload"/><origin xyz="0.05 -0.1 0.2" rpy="0.5 0 1"/></joint>
  <link name="payload"><inertial><origin xyz="0.02 0 0.03"/><mass value="1.5"/>
    <inertia ixx="0.004" iyy="0.006" izz="0.005" ixy="0.0001" ixz="0" iyz="0"/></inertial></link>
  <joint name="j4" type="prismatic"><parent link="l3"/><child link="l4"/><origin xyz="0 0 0.3"/>
    <axis xyz="0 0 1"/><limit lower="0" upper="0.2" velocity="1" effort="1"/></joint>
  <link name="l4"><inertial><origin xyz="0 0.01 0.04"/><mass value="0.5"/>
    <inertia ixx="0.001" iyy="0.001" izz="0.0005" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="tool_joint" type="fixed"><parent link="l4"/><child link="tool"/><origin xyz="0 0 0.1"/></joint>
  <link name="tool"/>
</robot>)";

}  // namespace surfctl::test
