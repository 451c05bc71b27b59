"""docs/defaults.md has a row, with its source, for every parameter of the wheelchair model and of the
three drivers, and the default it states is the one the code uses."""
import math
import os
import re

import pytest

from wheelchair_localization.drivers import encoder_odometry_node, nmea_gps_node, orientus_node
from wheelchair_localization.parameters import ParameterReader

ROOT = os.path.join(os.path.dirname(__file__), '..', '..')
DOC = os.path.join(ROOT, 'docs', 'defaults.md')
CHAIR_PARAMETERS = os.path.join(ROOT, 'src', 'ros', 'chair_model_parameters.cpp')
CHAIR_HEADERS = [os.path.join(ROOT, 'include', 'wheelchair_localization', 'chair', name)
                 for name in ('chair_model.h', 'compass_model.h', 'gps_fix_model.h', 'gyro_bias_options.h',
                              'magnetic_field_check.h', 'multipath_step_detector.h', 'odometry_scale_options.h',
                              'wheel_odometry_model.h')]


def read(path):
    with open(path) as source:
        return source.read()


def doc_rows(heading):
    """name -> (default cell, source cell) of the table under `heading`; a row may name several
    parameters (`a`, `b`), and a driver row names them after its driver ('orientus_driver: `x`')."""
    section = read(DOC).split('## ' + heading, 1)[1].split('\n## ', 1)[0]
    rows = {}
    for line in section.splitlines():
        cells = [cell.strip() for cell in line.strip().strip('|').split('|')]
        if len(cells) != 3 or cells[0] in ('parameter', 'driver, parameter') or set(cells[0]) <= set('-'):
            continue
        owner = cells[0].split(':', 1)[0].strip('`') if ':' in cells[0] else None
        names = re.findall(r'`(\w+)`', cells[0].split(':', 1)[-1])
        defaults = [piece.strip() for piece in cells[1].split(';')[0].split(',')]
        for index, name in enumerate(names):
            default = defaults[index] if len(defaults) == len(names) else cells[1]
            rows[(owner, name)] = (default, cells[2])
    return rows


def leading_number(text):
    match = re.match(r'\s*`?([-+]?[0-9.]+(?:e[-+]?[0-9]+)?)', text)
    return float(match.group(1)) if match else None


def chair_code_defaults():
    """name -> default of every numeric wheelchair-model parameter, from its reading line (a literal, or
    the options struct's member initialiser it names)."""
    initialisers = {}
    for header in CHAIR_HEADERS:
        for member, value in re.findall(r'double (\w+) = ([-+0-9.e]+);', read(header)):
            initialisers.setdefault(member, float(value))
    defaults = {}
    for name, expression in re.findall(r'readDouble\(source, "(\w+)",\s*([^,]+),', read(CHAIR_PARAMETERS)):
        expression = expression.strip()
        if re.match(r'^[-+0-9.e]+$', expression):
            defaults[name] = float(expression)
        else:
            defaults[name] = initialisers[expression.split('.')[-1]]
    return defaults


def chair_parameter_names():
    """Every name the wheelchair model's loader reads (readDouble(source, "name", ...) and the like)."""
    return sorted(set(re.findall(r'read\w+\(source, "(\w+)"', read(CHAIR_PARAMETERS))))


def test_every_wheelchair_model_parameter_has_a_row_with_its_source():
    rows = doc_rows('The wheelchair model')
    names = chair_parameter_names()
    assert len(names) > 40
    missing = [name for name in names if (None, name) not in rows]
    assert not missing, 'docs/defaults.md has no row for %s' % missing
    assert all(len(rows[(None, name)][1]) > 20 for name in names)


def test_the_wheelchair_model_defaults_stated_are_the_codes():
    rows = doc_rows('The wheelchair model')
    defaults = chair_code_defaults()
    assert len(defaults) > 30
    for name, value in defaults.items():
        stated = leading_number(rows[(None, name)][0])
        assert stated is not None, '%s: no number in %r' % (name, rows[(None, name)][0])
        assert math.isclose(stated, value, rel_tol=1e-9), '%s: docs say %s, the code %s' % (name, stated, value)


class RecordingSource(object):
    """A parameter server that holds nothing: every parameter takes its default, which is recorded."""

    def __init__(self):
        self.defaults = {}

    def __call__(self, name, default):
        self.defaults[name.lstrip('~')] = default
        return default


@pytest.mark.parametrize('owner,module', [('encoder_odometry', encoder_odometry_node),
                                          ('orientus_driver', orientus_node),
                                          ('nmea_gps_driver', nmea_gps_node)])
def test_every_driver_parameter_has_a_row_with_the_default_the_driver_uses(owner, module):
    source = RecordingSource()
    module.load_parameters(ParameterReader(source))
    rows = doc_rows('Drivers')
    assert len(source.defaults) >= 8
    for name, default in source.defaults.items():
        row = rows.get((owner, name), rows.get(('all', name)))
        assert row is not None, 'docs/defaults.md has no row for %s\'s %s' % (owner, name)
        assert len(row[1]) > 20, '%s %s: no source' % (owner, name)
        if isinstance(default, bool) or not isinstance(default, (int, float)):
            continue
        if owner is not None and (owner, name) in rows:
            assert math.isclose(leading_number(row[0]), default, rel_tol=1e-9), \
                '%s %s: docs say %s, the driver %s' % (owner, name, row[0], default)
