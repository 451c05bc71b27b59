from wheelchair_localization import shared_data


def test_missing_capture_gives_a_reason_naming_the_path(monkeypatch, tmp_path):
    monkeypatch.setenv('WHEELCHAIR_SHARED_DATA', str(tmp_path))
    path, reason = shared_data.shared_data_file('bags', 'nothing.bag')
    assert path is None
    assert str(tmp_path) in reason and 'absent' in reason


def test_present_capture_is_found(monkeypatch, tmp_path):
    (tmp_path / 'bags').mkdir()
    (tmp_path / 'bags' / 'x.bag').write_bytes(b'#ROSBAG V2.0\n')
    monkeypatch.setenv('WHEELCHAIR_SHARED_DATA', str(tmp_path))
    path, reason = shared_data.shared_data_file('bags', 'x.bag')
    assert reason is None and path.endswith('x.bag')


def test_default_location_is_beside_the_repository(monkeypatch):
    monkeypatch.delenv('WHEELCHAIR_SHARED_DATA', raising=False)
    assert shared_data.shared_data_dir().endswith('/shared/data')
