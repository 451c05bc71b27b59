"""The simulator node's clock: simulated time (/clock, any ~rate) unless /use_sim_time is false, when it runs
on the wall clock and only in real time; a ~rate it cannot keep is refused with the parameter named."""
import pytest

from wheelchair_localization.parameters import ParameterError, ParameterReader
from wheelchair_localization.sim import simulator_node
from wheelchair_localization.sim.offline_run import dictionary_get_param


def load(values):
    get = dictionary_get_param(dict({'~route': 'corridor_loop'}, **values))
    return simulator_node.load_parameters(ParameterReader(get), get)


def test_simulated_time_takes_any_rate():
    parameters = load({'/use_sim_time': True, '~rate': 4.0})
    assert not parameters.wall_clock and parameters.rate == 4.0


def test_wall_clock_runs_in_real_time_only():
    parameters = load({'/use_sim_time': False})
    assert parameters.wall_clock and parameters.rate == 1.0
    with pytest.raises(ParameterError, match=r'~rate.*use_sim_time'):
        load({'/use_sim_time': False, '~rate': 2.0})


def test_without_use_sim_time_set_rospy_reads_the_wall_clock_and_so_does_the_simulator():
    assert load({}).wall_clock
