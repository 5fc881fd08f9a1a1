"""Lets a bare `python3 -m pytest` find the core modules and robot.yaml of the source tree."""
import os
import sys

import pytest
import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
PKG = os.path.normpath(os.path.join(HERE, '..', '..'))
sys.path.insert(0, os.path.join(PKG, 'src'))


@pytest.fixture(scope='session')
def robot():
    """Drive constants from andabata_description/config/robot.yaml (one fact in one place)."""
    with open(os.path.join(PKG, '..', 'andabata_description', 'config', 'robot.yaml')) as f:
        return yaml.safe_load(f)['robot']


@pytest.fixture(scope='session')
def nav_config():
    with open(os.path.join(PKG, 'config', 'navigation.yaml')) as f:
        return yaml.safe_load(f)
