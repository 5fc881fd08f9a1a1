import os

import numpy as np
import pytest

from andabata_navigation.footprint import (FootprintError, check_footprint, circumradius,
                                           footprint_from_urdf, footprint_param, front_reach,
                                           half_width, link_origin_from_urdf)

URDF = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..',
                    'andabata_description', 'urdf', 'andabata.urdf')


def test_andabata_footprint_is_its_collision_geometry():
    with open(URDF) as f:
        fp = footprint_from_urdf(f.read())
    # chassis box 0.67 m long; wheel spheres of 0.1 m at y = +-0.23 m
    assert half_width(fp) == pytest.approx(0.33)
    assert front_reach(fp) == pytest.approx(0.335)
    assert circumradius(fp) == pytest.approx(np.hypot(0.335, 0.33))


def test_transforms_are_chained():
    urdf = """<robot name="r"><link name="base_link"/>
      <link name="arm"><collision><origin xyz="0 0.5 0" rpy="0 0 1.5707963"/>
        <geometry><box size="0.4 0.2 0.1"/></geometry></collision></link>
      <joint name="j" type="fixed"><parent link="base_link"/><child link="arm"/>
        <origin xyz="1 0 0"/></joint></robot>"""
    fp = footprint_from_urdf(urdf)
    assert np.allclose(fp.min(axis=0), [0.9, 0.3], atol=1e-6)
    assert np.allclose(fp.max(axis=0), [1.1, 0.7], atol=1e-6)


def test_the_scanner_stands_on_its_column():
    with open(URDF) as f:
        urdf = f.read()
    assert np.allclose(link_origin_from_urdf(urdf, 'laser_link'), [0.0, 0.0, 0.73])
    with pytest.raises(FootprintError, match="no link 'lidar'"):
        link_origin_from_urdf(urdf, 'lidar')


@pytest.mark.parametrize('text, words', [
    ('<robot', 'not valid XML'),
    ('<robot name="r"><link name="other"/></robot>', "no link 'base_link'"),
    ('<robot name="r"><link name="base_link"/></robot>', 'no collision geometry'),
    ('<robot name="r"><link name="base_link"><collision><geometry><mesh filename="a"/>'
     '</geometry></collision></link></robot>', 'meshes'),
])
def test_bad_urdf_names_the_problem(text, words):
    with pytest.raises(FootprintError, match=words):
        footprint_from_urdf(text)


def test_costmap_style_polygon_is_checked():
    assert half_width([[0.3, 0.2], [-0.3, 0.2], [-0.3, -0.25], [0.3, -0.25]]) == 0.25
    for bad in ([[0, 0], [1, 1]], [[1, 1], [2, 1], [2, 2]], 'square', [[0.1, float('nan')]] * 3):
        with pytest.raises(FootprintError):
            check_footprint(bad)


def test_footprint_param_reads_the_urdf_only_when_asked():
    square = [[0.3, 0.3], [-0.3, 0.3], [-0.3, -0.3], [0.3, -0.3]]
    assert footprint_param(square, lambda: pytest.fail('URDF read')).shape == (4, 2)
    with open(URDF) as f:
        urdf = f.read()
    assert np.array_equal(footprint_param('robot_description', lambda: urdf),
                          footprint_from_urdf(urdf))
    with pytest.raises(FootprintError):
        footprint_param('robot_descripton', lambda: urdf)   # a typo is not a polygon
