"""A magcal calibration file, loaded and applied to one magnetometer sample in plain Python: what
orientus_driver needs of the calibration, without numpy (the drivers decline it:
drivers/lean_imports.py). The fit itself (magcal.py) and the tool (magcal_tool.py) use numpy. ROS-free."""
import math

import yaml

# Multiply a value in the unit by this to get tesla.
TESLA_PER_UNIT = {'tesla': 1.0, 'microtesla': 1e-6, 'nanotesla': 1e-9, 'gauss': 1e-4, 'milligauss': 1e-7}


class CalibrationError(ValueError):
    """A fit that cannot be trusted, or a calibration file that cannot be used."""


def _numbers(value):
    """A list of finite floats, or None."""
    if not isinstance(value, (list, tuple)):
        return None
    try:
        numbers = [float(v) for v in value]
    except (TypeError, ValueError):
        return None
    return numbers if all(math.isfinite(v) for v in numbers) else None


def load_calibration(path):
    """A magcal YAML, checked, with hard_iron converted to tesla (for the driver)."""
    with open(path) as handle:
        calibration = yaml.safe_load(handle) or {}
    unit = calibration.get('unit', 'tesla')
    if unit not in TESLA_PER_UNIT:
        raise CalibrationError('%s: unit %r is not one of %s' % (path, unit, ', '.join(TESLA_PER_UNIT)))
    hard = _numbers(calibration.get('hard_iron', []))
    soft_rows = calibration.get('soft_iron', [])
    soft = [_numbers(row) for row in soft_rows] if isinstance(soft_rows, list) else None
    if hard is None or len(hard) not in (2, 3) or soft is None or len(soft) != len(hard) or \
            any(row is None or len(row) != len(hard) for row in soft):
        raise CalibrationError('%s: needs hard_iron (2 or 3 numbers) and a matching square soft_iron' % path)
    # W is dimensionless when the corrected field keeps the field's radius; only the offset has a unit.
    return {'hard_iron': [v * TESLA_PER_UNIT[unit] for v in hard], 'soft_iron': soft}


def apply_to_sample(calibration, field):
    """corrected = W (raw - hard_iron) for one (x, y, z); a planar calibration corrects x, y and passes z."""
    hard, soft = calibration['hard_iron'], calibration['soft_iron']
    offset = [f - h for f, h in zip(field, hard)]
    corrected = [sum(w * o for w, o in zip(row, offset)) for row in soft]
    return tuple(corrected) + tuple(float(v) for v in field[len(hard):])
