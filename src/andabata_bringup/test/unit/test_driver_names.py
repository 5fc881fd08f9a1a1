"""robot.launch's URDF with the drivers' joint names (driver_names.rename_joints)."""
import os
import xml.etree.ElementTree as ET

import pytest

from andabata_bringup.driver_names import JointNameError, rename_joints

URDF = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..',
                    'andabata_description', 'urdf', 'andabata.urdf')


@pytest.fixture(scope='module')
def urdf():
    with open(URDF) as f:
        return f.read()


def joints(text):
    return {j.get('name'): j for j in ET.fromstring(text).iter('joint')}


def test_the_rotating_mount_takes_the_drivers_name(urdf):
    out = joints(rename_joints(urdf, {'laser_rotation': 'hokuyo_motor'}))
    assert 'laser_rotation' not in out
    mount = out['hokuyo_motor']
    assert mount.get('type') == 'continuous'
    assert mount.find('child').get('link') == 'laser_mount_link'   # the same joint, renamed
    assert len(out) == len(joints(urdf))


def test_no_rename_keeps_the_description(urdf):
    assert joints(rename_joints(urdf, {})).keys() == joints(urdf).keys()
    assert 'laser_rotation' in joints(rename_joints(urdf, {'laser_rotation': 'laser_rotation'}))


def test_mimic_references_follow():
    urdf = ('<robot name="r"><link name="a"/><link name="b"/><link name="c"/>'
            '<joint name="j1" type="continuous"><parent link="a"/><child link="b"/></joint>'
            '<joint name="j2" type="continuous"><parent link="b"/><child link="c"/>'
            '<mimic joint="j1"/></joint></robot>')
    out = ET.fromstring(rename_joints(urdf, {'j1': 'motor'}))
    assert out.find("joint[@name='j2']/mimic").get('joint') == 'motor'


@pytest.mark.parametrize('renames, text', [
    ({'no_such_joint': 'x'}, "no joint 'no_such_joint'"),
    ({'laser_rotation': 'front_left_wheel'}, 'has a joint of that name'),
    ({'laser_rotation': ''}, 'bad new name'),
    ({'laser_rotation': 'a b'}, 'bad new name'),
    ({'laser_rotation': 'm', 'front_left_wheel': 'm'}, 'renamed alike'),
])
def test_bad_renames_are_named(urdf, renames, text):
    with pytest.raises(JointNameError, match=text):
        rename_joints(urdf, renames)


def test_not_a_urdf():
    with pytest.raises(JointNameError, match='not a URDF'):
        rename_joints('<robot', {})
