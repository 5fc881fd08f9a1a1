"""The workspace's package graph: every package.xml of src/ (catkin_pkg), no cycle between our
packages, and every use of one of our packages by a file a package installs or runs (launch
files, nodes, scripts, the Python core) declared as a dependency.

Tests and benches are left out of the second check: they run from the source tree with the
whole workspace built, and declaring them would close cycles (a perception rostest runs in the
simulator that bringup launches)."""
import ast
import os
import re

import pytest
from catkin_pkg.packages import find_packages
from catkin_pkg.topological_order import topological_order_packages

SRC = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..'))
NOT_RUNTIME = ('test', 'bench', 'doc')
LAUNCH_USE = re.compile(r'\$\(find (\w+)\)|\bpkg="(\w+)"')


def workspace():
    """{name: (directory, Package)} of every package under src/, conditions evaluated."""
    packages = {}
    for path, pkg in find_packages(SRC).items():
        pkg.evaluate_conditions(os.environ)
        packages[pkg.name] = (os.path.join(SRC, path), pkg)
    return packages


PACKAGES = workspace()


def declared(pkg, kinds):
    return {d.name for kind in kinds for d in getattr(pkg, kind) if d.evaluated_condition}


ALL_KINDS = ('buildtool_depends', 'build_depends', 'build_export_depends', 'exec_depends',
             'test_depends')


def ours(pkg):
    """Our packages that pkg depends on, through any kind of dependency."""
    return declared(pkg, ALL_KINDS) & PACKAGES.keys() - {pkg.name}


def find_cycle(edges):
    """One cycle [a, b, ..., a] of the directed graph {node: successors}, or None."""
    state = {}

    def visit(node, path):
        state[node] = 'open'
        for nxt in sorted(edges[node]):
            if state.get(nxt) == 'open':
                return path[path.index(nxt):] + [nxt]
            if nxt not in state:
                cycle = visit(nxt, path + [nxt])
                if cycle:
                    return cycle
        state[node] = 'done'
        return None

    for node in sorted(edges):
        if node not in state:
            cycle = visit(node, [node])
            if cycle:
                return cycle
    return None


def optional_imports(tree):
    """Import nodes inside `try: ... except ImportError`: optional, no dependency needed."""
    skip = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Try) and any(
                isinstance(h.type, ast.Name) and h.type.id in ('ImportError', 'ModuleNotFoundError')
                for h in node.handlers):
            for stmt in node.body:
                skip.update(id(n) for n in ast.walk(stmt)
                            if isinstance(n, (ast.Import, ast.ImportFrom)))
    return skip


def python_uses(text):
    """Top-level modules imported (not optionally) and string literals, of a Python source."""
    tree = ast.parse(text)
    skip = optional_imports(tree)
    for node in ast.walk(tree):
        if isinstance(node, ast.Import) and id(node) not in skip:
            for alias in node.names:
                yield alias.name.split('.')[0]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and id(node) not in skip:
            yield node.module.split('.')[0]
        elif isinstance(node, ast.Constant) and isinstance(node.value, str):
            yield node.value   # rospkg.get_path('x'), roslaunch x file.launch, rosrun x tool


def is_python(path):
    if path.endswith('.py'):
        return True
    with open(path, 'rb') as f:
        first = f.readline()
    return first.startswith(b'#!') and b'python' in first


def runtime_uses(directory):
    """{our package: [file, ...]} that the runtime files of a package directory use."""
    uses = {}
    for root, dirs, files in os.walk(directory):
        dirs[:] = [d for d in dirs if d not in NOT_RUNTIME and not d.startswith('.')]
        for name in files:
            path = os.path.join(root, name)
            if name.endswith(('.launch', '.xml')) and name != 'package.xml':
                with open(path) as f:
                    found = {a or b for a, b in LAUNCH_USE.findall(f.read())}
            elif is_python(path):
                with open(path) as f:
                    found = set(python_uses(f.read()))
            else:
                continue
            for used in found & PACKAGES.keys():
                uses.setdefault(used, []).append(os.path.relpath(path, SRC))
    return uses


def test_every_package_is_found():
    assert {'andabata_description', 'andabata_msgs', 'andabata_bullet_sim',
            'andabata_perception', 'andabata_navigation', 'andabata_bringup',
            'andabata_training'} <= PACKAGES.keys()


def test_no_cycle_between_our_packages():
    edges = {name: ours(pkg) for name, (_, pkg) in PACKAGES.items()}
    cycle = find_cycle(edges)
    assert cycle is None, 'dependency cycle: %s' % ' -> '.join(cycle)
    # catkin's own build order agrees (it marks a cycle with a None path)
    order = topological_order_packages(find_packages(SRC))
    assert all(path is not None for path, _ in order), order


@pytest.mark.parametrize('name', ['andabata_description', 'andabata_msgs'])
def test_bottom_packages_depend_on_none_of_ours(name):
    assert ours(PACKAGES[name][1]) == set()


@pytest.mark.parametrize('name', sorted(PACKAGES))
def test_runtime_uses_are_declared(name):
    directory, pkg = PACKAGES[name]
    runtime = declared(pkg, ('build_depends', 'exec_depends', 'build_export_depends'))
    missing = {used: files for used, files in runtime_uses(directory).items()
               if used != name and used not in runtime}
    assert not missing, '%s uses undeclared packages (add <exec_depend>): %s' % (name, missing)


def test_the_check_sees_launch_and_python_uses():
    """The scanner itself, on text: a check that finds nothing must be able to find something."""
    launch = '<include file="$(find andabata_bullet_sim)/x.launch"/><node pkg="andabata_msgs"/>'
    assert {a or b for a, b in LAUNCH_USE.findall(launch)} == {'andabata_bullet_sim',
                                                               'andabata_msgs'}
    source = ('import andabata_msgs.msg\nfrom andabata_navigation.footprint import x\n'
              'try:\n    import andabata_bullet_sim\nexcept ImportError:\n    pass\n'
              "path = get_path('andabata_bringup')\n")
    assert set(python_uses(source)) & PACKAGES.keys() == {'andabata_msgs', 'andabata_navigation',
                                                          'andabata_bringup'}
    assert find_cycle({'a': {'b'}, 'b': {'c'}, 'c': {'a'}}) == ['a', 'b', 'c', 'a']
    assert find_cycle({'a': {'b'}, 'b': set()}) is None
