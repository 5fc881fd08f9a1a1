"""The classifier's merge of points/no_return into points/classified (stamp-matched)."""
import numpy as np
import pytest

from andabata_msgs.msg import PointLabel
from andabata_msgs.cloud_arrays import CLASSIFIED, CloudLayoutError
from andabata_perception.point_classification import NoReturnMerger, no_return_points


def classified(n, label=PointLabel.TRAVERSABLE, x0=0.0):
    a = np.zeros(n, dtype=CLASSIFIED)
    a['x'] = x0 + np.arange(n)
    a['label'] = label
    return a


def no_return(n, x0=100.0):
    raw = np.zeros(n, dtype=CLASSIFIED)  # points/no_return has the same fields
    raw['x'] = x0 + np.arange(n)
    return no_return_points(raw)


def test_no_return_points_get_the_label_and_need_float_xyz():
    pts = no_return(3)
    assert pts.dtype == CLASSIFIED
    assert (pts['label'] == PointLabel.NO_RETURN).all()
    with pytest.raises(CloudLayoutError, match='z'):
        no_return_points(np.zeros(2, dtype=[('x', np.float32), ('y', np.float32)]))
    with pytest.raises(CloudLayoutError, match='float32'):
        no_return_points(np.zeros(2, dtype=[('x', np.float64), ('y', np.float32), ('z', np.float32)]))


def test_matching_stamp_appends_after_the_classified_points():
    m = NoReturnMerger(max_wait=0.5)
    assert m.add_no_return(10, no_return(4)) == []
    out = m.add_classified(10, 'header10', classified(5), now=0.0)
    assert len(out) == 1
    key, header, pts = out[0]
    assert key == 10 and header == 'header10'
    assert pts.shape[0] == 9
    assert (pts['x'][:5] == np.arange(5)).all()  # classified order kept, first
    assert (pts['label'][:5] == PointLabel.TRAVERSABLE).all()
    assert (pts['label'][5:] == PointLabel.NO_RETURN).all()
    assert (pts['x'][5:] == 100 + np.arange(4)).all()


def test_empty_no_return_cloud_releases_at_once():
    m = NoReturnMerger(max_wait=0.5)
    m.add_no_return(10, no_return(0))
    (_, _, pts), = m.add_classified(10, None, classified(5), now=0.0)
    assert pts.shape[0] == 5


def test_late_no_return_completes_the_waiting_cloud():
    m = NoReturnMerger(max_wait=0.5)
    assert m.add_classified(20, 'h', classified(3), now=0.0) == []
    (key, _, pts), = m.add_no_return(20, no_return(2))
    assert key == 20 and pts.shape[0] == 5


def test_cloud_without_its_no_return_goes_out_after_max_wait():
    m = NoReturnMerger(max_wait=0.5)
    assert m.add_classified(30, 'h', classified(3), now=1.0) == []
    assert m.expire(1.4) == []
    (key, _, pts), = m.expire(1.6)
    assert key == 30 and pts.shape[0] == 3 and (pts['label'] == PointLabel.TRAVERSABLE).all()
    assert m.expire(5.0) == []


def test_later_no_return_releases_the_cloud_whose_own_was_lost():
    m = NoReturnMerger(max_wait=10.0)
    m.add_classified(30, 'a', classified(3), now=0.0)
    m.add_classified(40, 'b', classified(2), now=0.0)
    out = m.add_no_return(40, no_return(1))
    assert [(k, p.shape[0]) for k, _, p in out] == [(30, 3), (40, 3)]
    # and a cloud older than the newest no-return cloud is not held at all
    (key, _, pts), = m.add_classified(35, 'c', classified(2), now=0.0)
    assert key == 35 and pts.shape[0] == 2


def test_output_stays_in_stamp_order():
    m = NoReturnMerger(max_wait=10.0)
    m.add_classified(30, 'a', classified(1), now=0.0)   # its no-return never comes
    m.add_no_return(40, no_return(2))                   # releases 30 as it is
    m.add_classified(50, 'c', classified(1), now=0.0)   # waits
    m.add_no_return(60, no_return(1))                   # releases 50 as it is
    out = m.add_classified(60, 'd', classified(1), now=0.0)
    assert [k for k, _, _ in out] == [60]


def test_zero_wait_never_holds():
    m = NoReturnMerger(max_wait=0.0)
    (key, _, pts), = m.add_classified(10, None, classified(2), now=0.0)
    assert pts.shape[0] == 2


def test_cache_is_bounded_and_stamps_going_back_start_over():
    m = NoReturnMerger(max_wait=1.0, cache_size=3)
    for k in range(10):
        m.add_no_return(k, no_return(1))
    assert sorted(m.no_return) == [7, 8, 9]
    # simulator restart: stamps from the start again; the stale cache must not match
    m.add_classified(100, 'w', classified(1), now=0.0)
    out = m.add_no_return(2, no_return(3))
    assert [k for k, _, _ in out] == [100]
    assert sorted(m.no_return) == [2]
    (key, _, pts), = m.add_classified(2, None, classified(1), now=0.0)
    assert pts.shape[0] == 4
