"""Routes drawn per seed: closed, reproducible, of their family's length, and with the features the
shipped routes have (bends, S-bends, doorways indoors, ramps in pairs, stops), held to the route rules."""
import math

import pytest

from wheelchair_localization.sim.chair_motion import ChairMotion
from wheelchair_localization.sim.route_generator import FAMILIES, generate_route
from wheelchair_localization.sim.routes import route_length_m

LENGTHS_M = {'indoor': (40.0, 150.0), 'outdoor': (150.0, 500.0), 'outdoor_long': (1000.0, 2000.0)}


@pytest.mark.parametrize('family, seed', [('indoor', 1), ('indoor', 7), ('outdoor', 2), ('outdoor_long', 3)])
def test_a_drawn_route_is_a_closed_loop_of_its_familys_length(family, seed):
    route = generate_route(family, seed)
    low, high = LENGTHS_M[family]
    assert low <= route_length_m(route) <= high
    assert route.environment == FAMILIES[family][0]
    motion = ChairMotion(route)
    while not motion.finished:
        motion.step(0.01)
    assert math.hypot(motion.pose.x_m, motion.pose.y_m) < 1e-4  # the start, to the slopes' integration
    assert abs(math.atan2(math.sin(motion.pose.yaw_rad), math.cos(motion.pose.yaw_rad))) < 1e-9
    assert abs(motion.pose.z_m) < 0.1


def test_the_same_seed_draws_the_same_route_and_others_differ():
    assert generate_route('outdoor', 5) == generate_route('outdoor', 5)
    assert generate_route('outdoor', 5).segments != generate_route('outdoor', 6).segments


def test_over_many_seeds_the_routes_have_what_a_chairs_day_has():
    indoor = [generate_route('indoor', seed) for seed in range(1, 31)]
    outdoor = [generate_route('outdoor', seed) for seed in range(1, 31)]
    segments = [s for route in indoor + outdoor for s in route.segments]
    assert any(s.kind == 'arc' for s in segments) and any(s.kind == 'turn' for s in segments)
    assert any(s.speed_mps for route in indoor for s in route.segments)  # doorways
    assert any(s.gps_view == 'obstructed' for route in outdoor for s in route.segments)
    s_bends = sum(1 for route in indoor + outdoor for a, b in zip(route.segments, route.segments[1:])
                  if a.kind == b.kind == 'arc' and a.curvature_per_m == -b.curvature_per_m)
    assert s_bends > 0
    for route in indoor + outdoor:  # every ramp up is matched by one down of the same length
        ups = sorted(s.amount for s in route.segments if s.grade > 0)
        downs = sorted(s.amount for s in route.segments if s.grade < 0)
        assert ups == downs


def test_an_unknown_family_is_refused():
    with pytest.raises(ValueError, match='family'):
        generate_route('moon', 1)
