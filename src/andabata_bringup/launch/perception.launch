<!-- Perception: scan assembly, kNN features and the traversability classifier (headless).
     A thin include of andabata_perception's own launch file, so mission.launch and
     playback.launch start the very same nodes. -->
<launch>
  <arg name="use_sim_time" default="true"/>
  <param name="/use_sim_time" value="$(arg use_sim_time)"/>
  <include file="$(find andabata_perception)/launch/perception.launch"/>
</launch>
