"""The URDF with the joint names real drivers publish (robot.launch's robot_description).

robot_state_publisher takes the joint angles of joint_states by name: the scanner's rotating
mount is `laser_rotation` in our URDF, and a motor driver that calls it otherwise would leave
laser_link without a transform. Renaming the joint in the description read at launch (there is
no xacro on Debian) keeps the URDF file the one place of the robot's geometry.
"""
import xml.etree.ElementTree as ET


class JointNameError(ValueError):
    pass


def rename_joints(urdf, renames):
    """The URDF text with joints renamed {urdf_name: driver_name}, also where other elements
    refer to them (mimic, transmission). Raises JointNameError naming what is wrong."""
    try:
        robot = ET.fromstring(urdf)
    except ET.ParseError as err:
        raise JointNameError('not a URDF: %s' % err)
    joints = {j.get('name'): j for j in robot.iter('joint') if j.get('name')}
    for old, new in renames.items():
        if old not in joints:
            raise JointNameError('no joint %r in the URDF (its joints: %s)'
                                 % (old, ', '.join(sorted(joints))))
        if not new or any(c.isspace() for c in new):
            raise JointNameError('bad new name %r for joint %r' % (new, old))
        if new != old and new in joints:
            raise JointNameError('joint %r cannot be renamed %r: the URDF has a joint of '
                                 'that name' % (old, new))
    if len(set(renames.values())) != len(renames):
        raise JointNameError('two joints renamed alike: %r' % renames)
    for element in robot.iter():
        # <joint name=...>, <mimic joint=...>, <transmission><joint name=...>
        key = 'name' if element.tag == 'joint' else 'joint' if element.tag == 'mimic' else None
        if key and element.get(key) in renames:
            element.set(key, renames[element.get(key)])
    return ET.tostring(robot, encoding='unicode')
