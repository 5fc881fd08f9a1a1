"""World files: loading, validation errors that name file and field, terrain, generator."""
import numpy as np
import pytest

from andabata_bullet_sim import config, generator, world


def test_default_world_loads_and_has_every_hazard():
    w = world.load_world(config.DEFAULT_WORLD)
    classes = {o['class'] for o in w.objects}
    assert {'rock', 'tree', 'grass', 'fence', 'barrier', 'puddle', 'ditch'} <= classes
    t = world.build_terrain(w)
    zmin, zmax = t.z_range()
    assert zmax - zmin >= 2.0 + 0.5  # hills plus the ditches
    assert all(d['depth'] >= 0.5 for d in w.objects_of('ditch'))


def test_ditch_is_carved_into_the_terrain():
    w = world.parse_world({'extent': [20, 20], 'objects': [
        {'class': 'ditch', 'x': 2, 'y': 0, 'length': 4, 'width': 1.2, 'depth': 0.7}]}, 'd.yaml')
    t = world.build_terrain(w)
    assert t.height_at(2.0, 0.0) == pytest.approx(-0.7)
    assert t.height_at(-5.0, 0.0) == pytest.approx(0.0)


@pytest.mark.parametrize('text, words', [
    ('extent: [50, 50]\nobjects:\n  - {class: volcano, x: 1, y: 2}\n', ['w.yaml', 'objects[0]', 'volcano']),
    ('extent: [50, 50]\nobjects:\n  - {class: rock, x: 1, y: 2, size: [1, 2]}\n', ['w.yaml', 'objects[0]', 'size']),
    ('extent: [50, 50]\nobjects:\n  - {class: rock, x: 1, size: [1, 1, 1]}\n', ['w.yaml', 'y', 'missing']),
    ('extent: [50, 50]\nobjects:\n  - {class: tree, x: 1, y: 2, trunk_radius: -1}\n', ['w.yaml', 'trunk_radius']),
    ('extent: [50, 50]\nobjects:\n  - {class: box, x: 99, y: 2, size: [1, 1, 1]}\n', ['w.yaml', 'outside']),
    ('extent: [50]\n', ['w.yaml', 'extent']),
    ('extent: [50, 50]\ncolour: red\n', ['w.yaml', 'colour']),
    ('extent: [50, 50]\nterrain: {type: lava}\n', ['w.yaml', 'terrain.type']),
    ('extent: [50, 50]\nterrain: {type: heightmap, file: nowhere.png, resolution: 0.5}\n', ['w.yaml', 'terrain.file', 'not found']),
    ('extent: [50, 50]\nstart: {x: 0, y: 0, yaw: north}\n', ['w.yaml', 'start.yaw']),
    ('extent: [50, 50\n', ['w.yaml', 'YAML']),
])
def test_bad_world_names_file_and_field(tmp_world, text, words):
    path = tmp_world(text)
    with pytest.raises(world.WorldError) as e:
        world.build_terrain(world.load_world(path))
    for w in words:
        assert w in str(e.value)


def test_missing_file_is_a_world_error():
    with pytest.raises(world.WorldError):
        world.load_world('/nonexistent/world.yaml')


def test_heightmap_png_and_npy(tmp_world, tmp_path):
    from PIL import Image
    img = np.zeros((11, 21), dtype=np.uint16)
    img[0, :] = 1000  # row 0 = the northern edge
    Image.fromarray(img).save(str(tmp_path / 'h.png'))
    np.save(str(tmp_path / 'h.npy'), img.astype(float))
    for f in ('h.png', 'h.npy'):
        p = tmp_world('extent: [20, 10]\nterrain: {type: heightmap, file: %s, resolution: 1.0, '
                      'height_scale: 0.001}\n' % f, f + '.yaml')
        t = world.build_terrain(world.load_world(p))
        assert t.height_at(0.0, 5.0) == pytest.approx(1.0)
        assert t.height_at(0.0, -5.0) == pytest.approx(0.0)


def test_padded_terrain_continues_at_the_edge_heights():
    terrain = {'type': 'procedural', 'seed': 3, 'relief': 1.0, 'resolution': 0.2}
    w = world.parse_world({'extent': [10, 10], 'terrain': terrain}, 'w.yaml')
    t = world.build_terrain(w)
    p = t.padded(3.0)
    assert p.heights.shape == (t.heights.shape[0] + 30, t.heights.shape[1] + 30)
    xs, ys = np.linspace(-8, 8, 33), np.linspace(-8, 8, 33)
    np.testing.assert_allclose(p.height_at(xs, ys), t.height_at(xs, ys))
    assert p.heights[0, 0] == t.heights[0, 0] and p.heights[-1, 5] == t.heights[-1, 0]
    flat = world.build_terrain(world.parse_world({'extent': [10, 10]}, 'f.yaml'))
    assert flat.padded(3.0) is flat


def test_heightmap_of_the_wrong_size_is_rejected(tmp_world, tmp_path):
    np.save(str(tmp_path / 'h.npy'), np.zeros((5, 5)))
    p = tmp_world('extent: [20, 10]\nterrain: {type: heightmap, file: h.npy, resolution: 1.0}\n')
    with pytest.raises(world.WorldError, match='resolution'):
        world.build_terrain(world.load_world(p))


def test_generator_is_deterministic_and_valid():
    a, b, c = generator.world_yaml(7), generator.world_yaml(7), generator.world_yaml(8)
    assert a == b
    assert a != c
    w = world.parse_world(generator.generate_world(7), 'g.yaml')
    t = world.build_terrain(w)
    assert w.extent == [50.0, 50.0]
    assert len(w.objects_of('ditch')) >= 3
    h = t.heights
    assert h.max() - h.min() >= 2.0


def test_generated_objects_keep_mission_anchors_free():
    for seed in range(5):
        w = world.parse_world(generator.generate_world(seed), 'g.yaml')
        for o in w.objects:
            if o['class'] in ('fence', 'barrier') or o.get('name') == 'landmark_rock':
                continue
            for ax, ay in generator.ANCHORS:
                assert np.hypot(o['x'] - ax, o['y'] - ay) > generator.ANCHOR_CLEARANCE


def test_default_world_is_generate_world_seed_1():
    with open(config.DEFAULT_WORLD) as f:
        assert f.read() == generator.world_yaml(1)
