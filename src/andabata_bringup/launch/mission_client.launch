<!-- The navigation package's client: sends a mission file to the FollowWaypoints server. -->
<launch>
  <arg name="mission"/>
  <node pkg="andabata_navigation" type="send_mission_node.py" name="mission_client"
        args="$(arg mission) --wait 120"/>
</launch>
