"""The generated message classes exist and carry the constants the stack relies on."""
import andabata_msgs.msg as m
import andabata_msgs.srv as s


def test_cell_and_point_labels_are_distinct():
    cells = {m.PolarTraversabilityMap.EMPTY, m.PolarTraversabilityMap.TRAVERSABLE,
             m.PolarTraversabilityMap.NONTRAVERSABLE, m.PolarTraversabilityMap.INDEFINITE}
    points = {m.PointLabel.TRAVERSABLE, m.PointLabel.NONTRAVERSABLE, m.PointLabel.INDEFINITE,
              m.PointLabel.NO_RETURN}
    assert len(cells) == 4
    assert len(points) == 4 and m.PointLabel.NONE not in points


def test_map_round_trip_serialisation():
    from io import BytesIO
    src = m.PolarTraversabilityMap(num_sectors=32, map_index=2, scan_id=7,
                                   radii=[0.73, 1.51], labels=[1] * 32,
                                   point_counts=list(range(32)))
    buf = BytesIO()
    src.serialize(buf)
    dst = m.PolarTraversabilityMap().deserialize(buf.getvalue())
    assert dst.scan_id == 7 and dst.map_index == 2
    assert list(dst.point_counts) == list(range(32))


def test_action_and_service_generated():
    goal = m.FollowWaypointsGoal(waypoints=[m.Waypoint(frame=m.Waypoint.FRAME_LOCAL, east=3.0)],
                                 proximity_radius=3.0)
    assert goal.waypoints[0].east == 3.0
    assert hasattr(m, 'FollowWaypointsAction') and hasattr(s, 'SetPose')
