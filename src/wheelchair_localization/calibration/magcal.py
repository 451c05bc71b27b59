"""Magnetometer hard- and soft-iron calibration. ROS-free, numpy.

A magnetometer turned through all orientations in a constant field should see
a sphere; iron on the chair makes it an offset (hard iron) ellipsoid (soft
iron). The ellipsoid is fitted with Li & Griffiths' ellipsoid-specific least
squares (2004); for a chair that only turns about its vertical axis, the
horizontal components trace an ellipse, fitted with Fitzgibbon's direct
ellipse-specific method (in Halir & Flusser's numerically stable form). Either
gives corrected = W (raw - hard_iron) on a sphere (circle) whose radius is the
fitted ellipsoid's geometric-mean semi-axis, so the units stay the input's.
"""
import math
from collections import OrderedDict

import numpy as np

from wheelchair_localization.calibration.calibration_file import CalibrationError

MIN_POINTS_3D = 20
MIN_POINTS_2D = 10
# Directions from the centre fall in 4 equal-area latitude bands x 8 longitudes; by default a fit needs
# half of them. Turning about one axis only fills 1 or 2 bands: that calls for the planar fit.
SPHERE_BINS = (4, 8)
MIN_SPHERE_COVERAGE = 0.5
CIRCLE_BINS = 12
MIN_CIRCLE_COVERAGE = 0.75  # 270 degrees of heading
# Below the coverage asked for, a fit is still accepted (with a warning) when the corrected field's
# magnitude spreads by at most this fraction of the field: a residual of 2% can turn the corrected
# horizontal field by at most atan(0.02) = 1.1 degrees, about the Orientus' own dynamic heading
# accuracy (1 degree), so the calibration would not be the larger heading error. With more spread a
# fit on part of the sphere is extrapolating, and is refused.
MAX_RESIDUAL_SPREAD_BELOW_COVERAGE = 0.02
# Whatever is asked for, a fit is never kept below these: on a patch of the sphere the algebraic fit is
# biased towards a smaller, shifted ellipsoid that neither the residuals nor the halves reveal (a cap
# covering a quarter of the directions, with 0.6% noise, put the hard iron 15% of the field off with
# residuals of 0.7% and halves agreeing to 1.3%: test_magcal.py). Half a turn still fits (planar).
FLOOR_SPHERE_COVERAGE = 0.375
FLOOR_CIRCLE_COVERAGE = 0.5


def _finite_rows(samples, columns):
    data = np.asarray(samples, dtype=float)
    if data.ndim != 2 or data.shape[1] < columns:
        raise CalibrationError('samples must be rows of %d values' % columns)
    data = data[:, :columns]
    finite = np.all(np.isfinite(data), axis=1)
    return data[finite], int((~finite).sum())


def _symmetric_sqrt(matrix):
    values, vectors = np.linalg.eigh(matrix)
    return vectors @ np.diag(np.sqrt(values)) @ vectors.T


def sphere_coverage(points, centre):
    directions = points - centre
    norms = np.linalg.norm(directions, axis=1)
    directions = directions[norms > 0] / norms[norms > 0, None]
    bands, longitudes = SPHERE_BINS
    band = np.clip(((directions[:, 2] + 1.0) / 2.0 * bands).astype(int), 0, bands - 1)  # z is equal-area
    longitude = ((np.arctan2(directions[:, 1], directions[:, 0]) + math.pi) / (2 * math.pi) * longitudes).astype(int)
    return len(set(zip(band, np.clip(longitude, 0, longitudes - 1)))) / float(bands * longitudes)


def circle_coverage(points, centre):
    angles = np.arctan2(points[:, 1] - centre[1], points[:, 0] - centre[0])
    bins = ((angles + math.pi) / (2 * math.pi) * CIRCLE_BINS).astype(int)
    return len(set(np.clip(bins, 0, CIRCLE_BINS - 1))) / float(CIRCLE_BINS)


def fit_ellipsoid(points):
    """Li & Griffiths: returns (centre, A) with (p - centre)^T A (p - centre) = 1."""
    x, y, z = points.T
    design = np.array([x * x, y * y, z * z, 2 * y * z, 2 * x * z, 2 * x * y, 2 * x, 2 * y, 2 * z, np.ones_like(x)])
    scatter = design @ design.T
    s11, s12, s22 = scatter[:6, :6], scatter[:6, 6:], scatter[6:, 6:]
    k = 4.0  # the constraint 4J - I^2 > 0 that makes the quadric an ellipsoid
    constraint = np.zeros((6, 6))
    constraint[:3, :3] = k / 2.0 - 1.0
    np.fill_diagonal(constraint[:3, :3], -1.0)
    constraint[3, 3] = constraint[4, 4] = constraint[5, 5] = -k
    try:
        s22_inv_s21 = np.linalg.solve(s22, s12.T)
        values, vectors = np.linalg.eig(np.linalg.solve(constraint, s11 - s12 @ s22_inv_s21))
    except np.linalg.LinAlgError:
        raise CalibrationError('the samples do not determine an ellipsoid (degenerate: too few, or coplanar)')
    v1 = np.real(vectors[:, np.argmax(np.real(values))])
    v2 = -s22_inv_s21 @ v1
    a, b, c, f, g, h = v1
    p, q, r, d = v2
    quadric = np.array([[a, h, g], [h, b, f], [g, f, c]])
    try:
        centre = -np.linalg.solve(quadric, np.array([p, q, r]))
    except np.linalg.LinAlgError:
        raise CalibrationError('the fitted quadric has no centre: the samples do not span an ellipsoid')
    scale = centre @ quadric @ centre - d
    shape = quadric / scale
    if not np.all(np.linalg.eigvalsh(shape) > 0):
        raise CalibrationError('the samples fit no ellipsoid (the best quadric is not closed)')
    return centre, shape


def fit_ellipse(points):
    """Fitzgibbon / Halir & Flusser: returns (centre, A) with (p - centre)^T A (p - centre) = 1."""
    x, y = points.T
    d1 = np.column_stack([x * x, x * y, y * y])
    d2 = np.column_stack([x, y, np.ones_like(x)])
    s1, s2, s3 = d1.T @ d1, d1.T @ d2, d2.T @ d2
    try:
        t = -np.linalg.solve(s3, s2.T)
    except np.linalg.LinAlgError:
        raise CalibrationError('the samples do not determine an ellipse (degenerate: too few, or on a line)')
    m = s1 + s2 @ t
    m = np.array([m[2] / 2.0, -m[1], m[0] / 2.0])
    values, vectors = np.linalg.eig(m)
    vectors = np.real(vectors)
    condition = 4 * vectors[0] * vectors[2] - vectors[1] ** 2
    candidates = np.nonzero(condition > 0)[0]
    if not len(candidates):
        raise CalibrationError('the samples fit no ellipse')
    a1 = vectors[:, candidates[0]]
    a, b, c = a1
    d, e, f = t @ a1
    conic = np.array([[a, b / 2.0], [b / 2.0, c]])
    try:
        centre = -np.linalg.solve(conic, np.array([d / 2.0, e / 2.0]))
    except np.linalg.LinAlgError:
        raise CalibrationError('the fitted conic has no centre')
    shape = conic / (centre @ conic @ centre - f)
    if not np.all(np.linalg.eigvalsh(shape) > 0):
        raise CalibrationError('the samples fit no ellipse (the best conic is not closed)')
    return centre, shape


def _halves_disagreement(points, fit):
    """Distance between the centres fitted to the even and the odd samples (inf if either fails)."""
    try:
        return float(np.linalg.norm(fit(points[0::2])[0] - fit(points[1::2])[0]))
    except CalibrationError:
        return float('inf')


def _spread(magnitudes):
    mean = float(np.mean(magnitudes))
    std = float(np.std(magnitudes))
    return std, std / mean if mean > 0 else float('inf')


def calibrate(samples, planar=False, min_coverage=None,
              max_residual_spread_below_coverage=MAX_RESIDUAL_SPREAD_BELOW_COVERAGE):
    """Fits the samples (rows x, y, z; x, y when planar); returns an ordered
    mapping with hard_iron, soft_iron (W), the coverage, the residual spread and
    `warnings` (a list of sentences). min_coverage (a fraction; default half the
    sphere, or 270 degrees when planar): below it the fit is kept, with a warning
    naming the coverage and the residual spread, only when that spread is at most
    max_residual_spread_below_coverage."""
    columns = 2 if planar else 3
    points, rejected = _finite_rows(samples, columns)
    minimum = MIN_POINTS_2D if planar else MIN_POINTS_3D
    if len(points) < minimum:
        raise CalibrationError('%d usable samples (%d not finite); the %s fit needs at least %d' % (
            len(points), rejected, 'planar' if planar else 'ellipsoid', minimum))
    if min_coverage is None:
        min_coverage = MIN_CIRCLE_COVERAGE if planar else MIN_SPHERE_COVERAGE
    if not 0.0 <= min_coverage <= 1.0:
        raise CalibrationError('min_coverage must be a fraction in [0, 1], got %r' % (min_coverage,))
    if planar:
        fit, exponent, coverage_of = fit_ellipse, -1.0 / 4.0, circle_coverage
        advice = 'turn the chair through more of a full turn'
    else:
        fit, exponent, coverage_of = fit_ellipsoid, -1.0 / 6.0, sphere_coverage
        advice = ('rotate the device through more orientations, or use --planar for a chair that only turns '
                  'about its vertical axis')
    try:
        centre, shape = fit(points)
    except CalibrationError as error:
        # Without a fit there is no centre to measure the coverage from; the samples' own mean makes
        # any patch look well covered.
        raise CalibrationError('%s; %s' % (error, advice))
    radius = np.linalg.det(shape) ** exponent
    soft_iron = radius * _symmetric_sqrt(shape)
    corrected = (points - centre) @ soft_iron.T
    # Directions as seen from the fitted centre, after the soft-iron correction: what the samples
    # really cover of the sphere (circle).
    coverage = coverage_of(corrected, np.zeros(columns))
    if planar:
        covered, wanted = '%.0f degrees of heading' % (360 * coverage), '%.0f degrees' % (360 * min_coverage)
    else:
        covered, wanted = '%.0f%% of the sphere of directions' % (100 * coverage), '%.0f%%' % (100 * min_coverage)
    below_coverage = coverage < min_coverage
    floor = FLOOR_CIRCLE_COVERAGE if planar else FLOOR_SPHERE_COVERAGE
    if coverage < floor:
        raise CalibrationError('the samples cover %s; below %s no fit is kept (on so small a part the fit is '
                               'biased, however small its residuals): %s' % (
                                   covered, ('%.0f degrees' % (360 * floor)) if planar else '%.1f%%' % (100 * floor),
                                   advice))
    before, before_relative = _spread(np.linalg.norm(points, axis=1))
    after, after_relative = _spread(np.linalg.norm(corrected, axis=1))
    warnings = []
    if below_coverage:
        residual = 'the fit leaves a field-magnitude spread of %.2f%%' % (100 * after_relative)
        if not after_relative <= max_residual_spread_below_coverage:
            raise CalibrationError('the samples cover %s (%s asked for) and %s (more than the %.1f%% accepted '
                                   'below that coverage): %s' % (covered, wanted, residual,
                                                                 100 * max_residual_spread_below_coverage, advice))
        # On part of a sphere small residuals do not prove much: an ellipsoid can hug a patch of noisy
        # samples and be wrong elsewhere. The interleaved halves of the samples (same coverage) are fitted
        # apart: each half's error is sqrt(2) times the whole fit's, so their difference is twice it,
        # and half the difference estimates the whole fit's error, held to the same 2% of the field.
        error = 0.5 * _halves_disagreement(points, fit) / radius
        if not error <= max_residual_spread_below_coverage:
            raise CalibrationError('the samples cover %s (%s asked for), and fits to their two halves put the hard '
                                   'iron %.1f%% of the field apart (an error of about %.1f%%, at most %.1f%% '
                                   'accepted): the samples do not determine the fit; %s' % (
                                       covered, wanted, 200 * error, 100 * error,
                                       100 * max_residual_spread_below_coverage, advice))
        residual += ' and an estimated hard-iron error of %.2f%% of the field (from fits to its halves)' % (
            100 * error)
        warnings.append('the samples cover %s, less than the %s asked for; %s (at most %.1f%% accepted), so the '
                        'calibration is kept: check it, or %s' % (covered, wanted, residual,
                                                                  100 * max_residual_spread_below_coverage, advice))
    result = OrderedDict()
    result['planar'] = planar
    result['hard_iron'] = [float(v) for v in centre]
    result['soft_iron'] = [[float(v) for v in row] for row in soft_iron]
    result['field_radius'] = float(radius)
    result['samples'] = int(len(points))
    result['rejected_not_finite'] = rejected
    result['coverage'] = float(coverage)
    result['magnitude_std_before'] = before
    result['magnitude_std_after'] = after
    result['magnitude_relative_spread_before'] = before_relative
    result['magnitude_relative_spread_after'] = after_relative
    result['min_coverage'] = float(min_coverage)
    result['warnings'] = warnings
    return result


def apply(calibration, field):
    """corrected = W (raw - hard_iron); a planar calibration corrects x, y and passes z."""
    field = np.asarray(field, dtype=float)
    hard = np.asarray(calibration['hard_iron'], dtype=float)
    soft = np.asarray(calibration['soft_iron'], dtype=float)
    n = len(hard)
    corrected = field.copy()
    corrected[..., :n] = (field[..., :n] - hard) @ soft.T
    return corrected
