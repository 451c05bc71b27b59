"""The udev rules (every line as udev reads it, and which names each device gets), the installer's
override file, the launch files' stable names and their fallback to the kernel's names."""
import glob
import os
import subprocess
import xml.etree.ElementTree as ElementTree

import pytest

from wheelchair_localization.bringup import udev_rules
from wheelchair_localization.drivers.serial_link import SerialLink
from wheelchair_localization.sim.pty_device import PtyDevice
from test_serial_link import read_until_connected

ROOT = os.path.join(os.path.dirname(__file__), '..', '..')
RULES = os.path.join(ROOT, 'udev', '99-wheelchair-localization.rules')
INSTALLER = os.path.join(ROOT, 'tools', 'install-udev-rules')


def package_rules():
    with open(RULES) as rules_file:
        return udev_rules.parse(rules_file.read())


def galileo():
    return udev_rules.Device('ttyACM0', attributes={'idVendor': '8086', 'idProduct': 'babe'})


def ftdi(serial='A10KX2Q8'):
    return udev_rules.Device('ttyUSB0', attributes={'idVendor': '0403', 'idProduct': '6001', 'serial': serial})


def prolific():
    return udev_rules.Device('ttyUSB1', attributes={'idVendor': '067b', 'idProduct': '2303'})


def test_every_rule_line_reads_as_udev_reads_it():
    rules = package_rules()
    assert len(rules) >= 8
    for rule in rules:
        for term in rule.terms:
            assert term.key in udev_rules.MATCH_KEYS | udev_rules.ASSIGN_KEYS
            assert term.operator in udev_rules.MATCH_OPERATORS + udev_rules.ASSIGN_OPERATORS
    labels = {t.value for r in rules for t in r.terms if t.key == 'LABEL'}
    gotos = {t.value for r in rules for t in r.terms if t.key == 'GOTO'}
    assert gotos <= labels


@pytest.mark.parametrize('line, complaint', [
    ('KERNEL="ttyUSB*", SYMLINK+="x"', 'not a key udev assigns'),
    ('SUBSYSTEM=="tty", MODE=="0660"', 'not a key udev compares'),
    ('ATTRS{idVendor}=="0403", SYMLINK+=x', 'cannot read'),
    ('ATTRS{idVendor}=="0403",', 'ends with a comma'),
    ('KERNEL=="ttyUSB*", MODE="660"', 'octal mode'),
    ('ATTRS=="0403", SYMLINK+="x"', 'takes an {attribute}'),
    ("KERNEL=='ttyUSB*', SYMLINK+=\"x\"", 'cannot read'),
])
def test_a_malformed_line_is_named(line, complaint):
    with pytest.raises(udev_rules.RuleError, match=complaint):
        udev_rules.parse_line(line, 3)


def test_each_device_gets_its_stable_name_for_the_dialout_group():
    rules = [package_rules()]
    for device, name in ((galileo(), 'wheelchair/encoders'), (ftdi(), 'wheelchair/imu'),
                         (prolific(), 'wheelchair/gps')):
        udev_rules.apply(rules, device)
        assert device.symlinks == [name]
        assert (device.mode, device.group) == ('0660', 'dialout')
        assert device.env['ID_MM_DEVICE_IGNORE'] == '1'
    other = udev_rules.apply(rules, udev_rules.Device('ttyUSB2', attributes={'idVendor': '10c4',
                                                                             'idProduct': 'ea60'}))
    assert other.symlinks == [] and other.mode is None
    removed = ftdi()
    removed.action = 'remove'
    assert udev_rules.apply(rules, removed).symlinks == []
    not_a_tty = udev_rules.Device('sdb', subsystem='block', attributes={'idVendor': '0403', 'idProduct': '6001'})
    assert udev_rules.apply(rules, not_a_tty).symlinks == []


def test_a_pinned_serial_number_takes_the_role_and_lookalikes_get_none(tmp_path):
    if os.geteuid() != 0 and not os.access(str(tmp_path), os.W_OK):
        pytest.skip('cannot write the rules directory')
    result = subprocess.run([INSTALLER, '--rules-dir', str(tmp_path), '--no-reload', '--imu-serial', 'FT4ORIENTUS'],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True, check=True)
    assert '98-wheelchair-localization-local.rules' in result.stdout
    files = []
    for path in sorted(glob.glob(str(tmp_path / '*.rules'))):  # udev's order: by file name
        with open(path) as rules_file:
            files.append(udev_rules.parse(rules_file.read()))
    assert len(files) == 2
    assert udev_rules.apply(files, ftdi('FT4ORIENTUS')).symlinks == ['wheelchair/imu']
    assert udev_rules.apply(files, ftdi('FTOTHER')).symlinks == []
    assert udev_rules.apply(files, prolific()).symlinks == ['wheelchair/gps']
    bad = subprocess.run([INSTALLER, '--rules-dir', str(tmp_path), '--no-reload', '--gps-serial', 'a"b'],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
    assert bad.returncode == 2 and 'not a USB serial number' in bad.stdout


def launch_defaults():
    """Every <arg name=... default=...> of the package's launch files."""
    defaults = {}
    for path in glob.glob(os.path.join(ROOT, 'launch', '**', '*.launch'), recursive=True):
        for arg in ElementTree.parse(path).getroot().iter('arg'):
            if 'default' in arg.attrib:
                defaults.setdefault(arg.attrib['name'], set()).add(arg.attrib['default'])
    return defaults


def test_each_stable_name_the_launch_files_use_is_made_by_a_rule():
    made = {'/dev/' + name for name in udev_rules.symlinks_made(package_rules())}
    defaults = launch_defaults()
    used = {value for values in defaults.values() for value in values if value.startswith('/dev/wheelchair/')}
    assert used == made == {'/dev/wheelchair/encoders', '/dev/wheelchair/imu', '/dev/wheelchair/gps'}
    assert defaults['encoder_port'] == {'/dev/wheelchair/encoders'}
    assert defaults['encoder_fallback_port'] == {'/dev/ttyACM0'}
    assert defaults['imu_fallback_port'] == {'/dev/ttyUSB0'}
    assert defaults['gps_fallback_port'] == {'/dev/ttyUSB1'}


def test_the_launch_file_gives_each_driver_its_stable_name_and_fallback():
    roslaunch_config = pytest.importorskip('roslaunch.config')
    config = roslaunch_config.load_config_default([os.path.join(ROOT, 'launch', 'outdoor.launch')], None,
                                                  verbose=False)
    params = {name: param.value for name, param in config.params.items()}
    for driver, stable, fallback in (('encoder_odometry', 'encoders', '/dev/ttyACM0'),
                                     ('orientus_driver', 'imu', '/dev/ttyUSB0'),
                                     ('nmea_gps_driver', 'gps', '/dev/ttyUSB1')):
        assert params['/%s/port' % driver] == '/dev/wheelchair/' + stable
        assert params['/%s/fallback_port' % driver] == fallback
    assert params['/nmea_gps_driver/baud'] == 4800
    simulated = roslaunch_config.load_config_default([(os.path.join(ROOT, 'launch', 'outdoor.launch'), ['sim:=true'])],
                                                     None, verbose=False)
    sim_params = {name: param.value for name, param in simulated.params.items()}
    assert sim_params['/orientus_driver/fallback_port'] == ''


def test_the_driver_falls_back_only_where_no_rules_are_installed(tmp_path):
    warnings = []
    stable_directory = tmp_path / 'wheelchair'
    with PtyDevice(str(tmp_path / 'ttyUSB0')) as kernel_named:
        # No stable names at all: the rules are not installed, the kernel's name is used, and the log says so.
        link = SerialLink(str(stable_directory / 'imu'), 115200, read_timeout_s=0.02,
                          fallback_port=kernel_named.link_path, log_warn=warnings.append)
        assert read_until_connected(link)
        assert link.port == kernel_named.link_path
        assert any('no udev rules installed' in w and kernel_named.link_path in w for w in warnings)
        link.close()
        # Rules installed (another device has its stable name) but this device is unplugged: no fallback,
        # the kernel's name may be another device's.
        stable_directory.mkdir()
        with PtyDevice(str(stable_directory / 'gps')):
            waiting = SerialLink(str(stable_directory / 'imu'), 115200, read_timeout_s=0.02,
                                 fallback_port=kernel_named.link_path)
            for _ in range(5):
                waiting.read()
            assert not waiting.connected and waiting.port == str(stable_directory / 'imu')
            # It appears: opened under its stable name, and never falls back afterwards.
            with PtyDevice(str(stable_directory / 'imu')):
                assert read_until_connected(waiting)
                assert waiting.port == str(stable_directory / 'imu')
            waiting.close()
        for _ in range(5):
            waiting.read()
        assert not waiting.connected and waiting.port == str(stable_directory / 'imu')
