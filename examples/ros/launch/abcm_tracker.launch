<?xml version="1.0"?>
<!-- SPDX-License-Identifier: BSD-3-Clause -->
<!-- abcm_tracker_node (docs/ros.md): tracks a garment's openings in an organized PointCloud2.
       roslaunch abcm abcm_tracker.launch model:=model.json
     The default topics are those of openni_launch and of the bags abcm sim writes. -->
<launch>
  <arg name="model" doc="model file: model.json, abcm init --out result.json or abcm sim's ground_truth.json"/>
  <arg name="points" default="/camera/depth_registered/points" doc="organized PointCloud2"/>
  <arg name="camera_info" default="/camera/rgb/camera_info" doc="CameraInfo of the cloud"/>
  <arg name="input" default="points" doc="points (PointCloud2) or depth (depth Image + CameraInfo)"/>
  <arg name="depth" default="/camera/depth_registered/image" doc="depth Image (input depth)"/>
  <arg name="mask" default="/camera/hand_mask" doc="mono8 mask of other objects (use_mask)"/>
  <arg name="use_mask" default="false" doc="synchronise the clouds with the mask"/>
  <arg name="fixed_frame" default="table" doc="the table's frame: z = 0 its top, z up"/>
  <arg name="config" default="constrained" doc="model configuration (as abcm track --config)"/>
  <arg name="points_per_opening" default="32"/>
  <arg name="skip_frames" default="-1" doc="clouds not tracked at the start (-1: auto)"/>
  <arg name="grasp_frames" default="[]" doc="tf frames of the grippers, e.g. [left_gripper]"/>
  <arg name="grasp_wait" default="0.0" doc="s to wait for a gripper frame at a cloud's stamp"/>
  <arg name="grasp_carry" default="0.0"/>
  <arg name="lost_frames" default="15"/>
  <arg name="threads" default="2"/>
  <arg name="node_name" default="abcm_tracker"/>
  <arg name="required" default="true"/>

  <node pkg="abcm" type="abcm_tracker_node" name="$(arg node_name)" output="screen"
        required="$(arg required)">
    <remap from="points" to="$(arg points)"/>
    <remap from="camera_info" to="$(arg camera_info)"/>
    <remap from="depth" to="$(arg depth)"/>
    <remap from="mask" to="$(arg mask)"/>
    <param name="model" value="$(arg model)"/>
    <param name="use_mask" value="$(arg use_mask)"/>
    <param name="input" value="$(arg input)"/>
    <param name="fixed_frame" value="$(arg fixed_frame)"/>
    <param name="config" value="$(arg config)"/>
    <param name="points" value="$(arg points_per_opening)"/>
    <param name="skip_frames" value="$(arg skip_frames)"/>
    <rosparam param="grasp_frames" subst_value="true">$(arg grasp_frames)</rosparam>
    <param name="grasp_wait" value="$(arg grasp_wait)"/>
    <param name="grasp_carry" value="$(arg grasp_carry)"/>
    <param name="lost_frames" value="$(arg lost_frames)"/>
    <param name="threads" value="$(arg threads)"/>
  </node>
</launch>
