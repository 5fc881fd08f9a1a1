import pytest

from andabata_evaluate.grid import GridError, Run, make_grid, parse_seeds, with_overlay_checked


def test_parse_seeds():
    assert parse_seeds('301-303,310') == [301, 302, 303, 310]
    assert parse_seeds(7) == [7]
    for bad in ('3-1', 'a', '1-', '1,1'):
        with pytest.raises(GridError):
            parse_seeds(bad)


def test_grid_is_every_world_times_noise_seed(tmp_path):
    w = tmp_path / 'w.yaml'
    w.write_text('x: 1\n')
    runs = make_grid(kinds=['natural', 'clutter'], seeds=[1, 2], world_files=[str(w)],
                     noise_seeds=[0, 5])
    assert len(runs) == 10
    assert runs[0].run_id == 'natural_001_n0'
    assert runs[1].run_id == 'natural_001_n5'
    assert runs[-1].run_id == 'w_n5'
    assert len({r.run_id for r in runs}) == 10


def test_run_id_depends_on_settings_not_on_order():
    a = Run(kind='natural', world_seed=3, launch_args=('overlay:=/a.yaml',))
    b = Run(kind='natural', world_seed=3, launch_args=('overlay:=/b.yaml',))
    assert a.run_id != b.run_id
    assert a.run_id.startswith('natural_003_n0_')
    assert a.run_id == Run(kind='natural', world_seed=3,
                           launch_args=('overlay:=/a.yaml',)).run_id
    assert a.inputs()['launch_args'] == 'overlay:=/a.yaml'


@pytest.mark.parametrize('kwargs, message', [
    (dict(kinds=['swamp'], seeds=[1]), 'unknown world kind'),
    (dict(kinds=['natural']), 'needs seeds'),
    (dict(world_files=['/nonexistent.yaml']), 'world file not found'),
    (dict(kinds=['natural'], seeds=[1], mission='/nonexistent.yaml'), 'mission file'),
    (dict(kinds=['natural'], seeds=[1], launch_args=['rtf=2']), 'name:=value'),
    (dict(), 'nothing to run'),
])
def test_bad_grid_is_refused(kwargs, message):
    with pytest.raises(GridError, match=message):
        make_grid(**kwargs)


def test_world_files_of_the_same_name_are_refused(tmp_path):
    for d in ('a', 'b'):
        (tmp_path / d).mkdir()
        (tmp_path / d / 'w.yaml').write_text('x: 1\n')
    with pytest.raises(GridError, match='share a name'):
        make_grid(world_files=[str(tmp_path / 'a' / 'w.yaml'), str(tmp_path / 'b' / 'w.yaml')])



def test_a_users_nav_overlay_must_exist_and_is_made_absolute(tmp_path, monkeypatch):
    with pytest.raises(GridError, match='nav_overlay file not found: /nonexistent.yaml'):
        with_overlay_checked(['nav_overlay:=/nonexistent.yaml'])
    (tmp_path / 'o.yaml').write_text('steering_node: {g: 1.2}\n')
    monkeypatch.chdir(tmp_path)
    assert with_overlay_checked(['nav_overlay:=o.yaml', 'x:=1']) == (
        'nav_overlay:=%s' % (tmp_path / 'o.yaml'), 'x:=1')
