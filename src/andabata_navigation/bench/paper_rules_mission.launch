<!-- "Before" runs of the README's figures: bringup's mission.launch with the paper's rules in
     place of ours (navigation: one centre line per sector, no obstacle points, no drop cells,
     no scan filling, no obstacle memory; perception: no no-return regions, so water reads as
     empty ground as in the paper). Run through run_mission's launch option: the commands are
     in bench/figure_failures.py. Later parameters override the included ones. -->
<launch>
  <arg name="world"/>
  <arg name="mission"/>
  <arg name="seed" default="0"/>
  <arg name="real_time_factor" default="1"/>
  <arg name="synchronous" default="false"/>
  <arg name="out" default="."/>
  <arg name="record" default="false"/>

  <include file="$(find andabata_bringup)/launch/mission.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="mission" value="$(arg mission)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="synchronous" value="$(arg synchronous)"/>
    <arg name="out" value="$(arg out)"/>
    <arg name="record" value="$(arg record)"/>
  </include>

  <rosparam ns="reactive_navigator">
    lines_per_sector: 1
    clearance_reach: 0.0
    negative_annuli: 0
    fill_from_previous_scan: false
    obstacle_memory: {max_age: 0.0}
    swept_arc: {enabled: false}
  </rosparam>
  <param name="scan_assembler/no_return/min_pixels" value="1000000000"/>
</launch>
